<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Flaw: straight to the target, through the no-fly zone -->
      <FlyToCoordinates coordinates="4;1;1.2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
