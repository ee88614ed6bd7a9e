<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Flaw: tries to pass over the zone, but it reaches the ceiling -->
      <MoveUp MoveUp_distance="1.3"/>
      <FlyToCoordinates coordinates="4;1;2.5"/>
      <MoveDown MoveDown_distance="1.3"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
