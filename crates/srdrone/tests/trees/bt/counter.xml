<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <Script code="count := 0; label := 'start'"/>
      <Repeat num_cycles="3">
        <Script code="count += 1"/>
      </Repeat>
      <Sleep msec="30"/>
      <ScriptCondition code="count == 3"/>
      <SubTree ID="Finish" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Finish">
    <Script code="label := 'done'"/>
  </BehaviorTree>
</root>
