<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <MoveForward MoveForward_distance="2"/>
      <!-- Flaw: right instead of left -->
      <MoveRight MoveRight_distance="2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
