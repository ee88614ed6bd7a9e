<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Flaw: 1.8 m is above the 0.8-1.3 m band -->
      <TakeOff takeoff_target="0;0;1.8"/>
      <FlyToCoordinates coordinates="1;1;1.8"/>
      <FlyToCoordinates coordinates="2;2;1.8"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
