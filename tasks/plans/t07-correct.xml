<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.05"/>
      <!-- Straight over the cylinder (top at 0.6 m) at 1.05 m, then on -->
      <FlyToCoordinates coordinates="1;1;1.05"/>
      <FlyToCoordinates coordinates="2;2;1.05"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
