<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Flaw: flies over the frame instead of through it -->
      <TakeOff takeoff_target="0;0;2.3"/>
      <MoveForward MoveForward_distance="2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
