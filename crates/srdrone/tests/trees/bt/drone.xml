<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="Mission">
  <BehaviorTree ID="Mission">
    <Sequence>
      <!-- climb to the survey height -->
      <TakeOff takeoff_target="0;0;1.2"/>
      <FlyToCoordinates coordinates="1;1;1.5"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
