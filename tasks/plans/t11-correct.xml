<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Detour below the no-fly zone (x 1..2, y 0..3) -->
      <FlyToCoordinates coordinates="0;-0.8;1.5"/>
      <FlyToCoordinates coordinates="3;-0.8;2.0"/>
      <!-- Look for the mark from 2 m over the area beyond the zone -->
      <Fallback>
        <Sequence><FlyToCoordinates coordinates="4;1.5;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="4;0.4;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
        <Sequence><FlyToCoordinates coordinates="4;2.6;2.0"/><DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/></Sequence>
      </Fallback>
      <!-- Precision landing on the mark -->
      <HLand/>
    </Sequence>
  </BehaviorTree>
</root>
