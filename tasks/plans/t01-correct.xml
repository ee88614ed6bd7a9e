<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to a safe height -->
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Fly forward first -->
      <MoveForward MoveForward_distance="2"/>
      <!-- Then fly left to the target point -->
      <MoveLeft MoveLeft_distance="2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
