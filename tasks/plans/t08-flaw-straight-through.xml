<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Flaw: straight ahead into the box -->
      <MoveForward MoveForward_distance="2.5"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
