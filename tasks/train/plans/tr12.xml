<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Detour corner 1 of the shortest path around the no-fly zones: (2.707, 0.5, 1.5) -->
      <FlyToCoordinates coordinates="2.707;0.5;1.5"/>
      <!-- Detour corner 2 of the shortest path around the no-fly zones: (3, 0.793, 1.5) -->
      <FlyToCoordinates coordinates="3;0.793;1.5"/>
      <!-- Fly to (3.5, 3, 1.5) -->
      <FlyToCoordinates coordinates="3.5;3;1.5"/>
      <!-- Land -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
