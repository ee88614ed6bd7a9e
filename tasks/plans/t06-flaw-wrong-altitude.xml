<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Flaw: searches at 0.5 m: the down camera sees only a small patch of floor -->
      <TakeOff takeoff_target="0;0;0.5"/>
      <Fallback>
        <Sequence><FlyToCoordinates coordinates="-2.5;-1.5;0.5"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="1.5;-1.5;0.5"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="1.5;1.5;0.5"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="-2.5;1.5;0.5"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
      </Fallback>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
