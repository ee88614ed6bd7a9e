<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Flaw: left first, then forward -->
      <MoveLeft MoveLeft_distance="2"/>
      <MoveForward MoveForward_distance="2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
