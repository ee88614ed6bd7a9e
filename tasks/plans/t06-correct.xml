<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Search from 2 m: the down camera sees about 2 m x 3.8 m of floor -->
      <TakeOff takeoff_target="0;0;2.0"/>
      <Fallback>
        <Sequence><FlyToCoordinates coordinates="-2.5;-1.5;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="-0.5;-1.5;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="1.5;-1.5;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="3.5;-1.5;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="3.5;1.5;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="1.5;1.5;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="-0.5;1.5;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="-2.5;1.5;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
      </Fallback>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
