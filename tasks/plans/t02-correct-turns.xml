<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Four sides: forward 2 m, then turn left 90 degrees -->
      <Repeat num_cycles="4">
        <Sequence>
          <MoveForward MoveForward_distance="2"/>
          <TurnLeft turn_attitude="90"/>
        </Sequence>
      </Repeat>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
