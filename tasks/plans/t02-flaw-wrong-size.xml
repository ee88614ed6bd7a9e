<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Flaw: 1 m sides instead of 2 m -->
      <Repeat num_cycles="4">
        <Sequence>
          <MoveForward MoveForward_distance="1"/>
          <TurnLeft turn_attitude="90"/>
        </Sequence>
      </Repeat>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
