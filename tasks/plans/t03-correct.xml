<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Detour below the no-fly zone (x 1..2, y 0..3), keeping 0.5 m from it -->
      <FlyToCoordinates coordinates="0;-0.8;1.2"/>
      <FlyToCoordinates coordinates="3;-0.8;1.2"/>
      <FlyToCoordinates coordinates="4;1;1.2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
