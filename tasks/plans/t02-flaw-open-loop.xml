<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <FlyToCoordinates coordinates="2;0;1.2"/>
      <FlyToCoordinates coordinates="2;2;1.2"/>
      <FlyToCoordinates coordinates="0;2;1.2"/>
      <!-- Flaw: the last side back to the start is missing; lands at the fourth corner -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
