<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Go around the box with 0.45 m clearance: (1.893, 1.1, 1.5) -->
      <FlyToCoordinates coordinates="1.893;1.1;1.5"/>
      <!-- Go around the box with 0.45 m clearance: (3.107, 1.1, 1.5) -->
      <FlyToCoordinates coordinates="3.107;1.1;1.5"/>
      <!-- Past the box: (4.31, 0.345, 1.5) -->
      <FlyToCoordinates coordinates="4.31;0.345;1.5"/>
      <!-- Land -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
