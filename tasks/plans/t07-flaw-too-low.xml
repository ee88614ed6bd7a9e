<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Flaw: 0.5 m is below the cylinder's top -->
      <TakeOff takeoff_target="0;0;0.5"/>
      <FlyToCoordinates coordinates="1;1;0.5"/>
      <FlyToCoordinates coordinates="2;2;0.5"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
