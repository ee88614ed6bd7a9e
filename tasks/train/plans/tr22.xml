<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Line up before the cylinder at 1.3 m height: (0.543, 0.362, 1.3) -->
      <FlyToCoordinates coordinates="0.543;0.362;1.3"/>
      <!-- Pass over the cylinder at 1.3 m: (1.5, 1, 1.3) -->
      <FlyToCoordinates coordinates="1.5;1;1.3"/>
      <!-- Continue past it: (2.457, 1.638, 1.3) -->
      <FlyToCoordinates coordinates="2.457;1.638;1.3"/>
      <!-- Land -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
