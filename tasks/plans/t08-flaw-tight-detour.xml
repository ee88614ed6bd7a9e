<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Flaw: the detour ignores the drone's size (0.3 m radius) -->
      <FlyToCoordinates coordinates="0;0.75;1.2"/>
      <FlyToCoordinates coordinates="2.5;0.75;1.2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
