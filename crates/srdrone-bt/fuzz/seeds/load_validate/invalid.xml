<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <AlwaysSucess/>
      <Inverter/>
      <Repeat num_cycle="3">
        <AlwaysSuccess/>
      </Repeat>
      <Sleep msec="soon"/>
      <SubTree ID="Mian"/>
    </Sequence>
  </BehaviorTree>
</root>
