<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Flaw: blind flight at 0.5 m, into the frame's bottom bar -->
      <TakeOff takeoff_target="0;0;0.5"/>
      <MoveForward MoveForward_distance="2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
