<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Flaw: straight across the no-fly zone -->
      <FlyToCoordinates coordinates="4;1.5;2.0"/>
      <DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/>
      <HLand/>
    </Sequence>
  </BehaviorTree>
</root>
