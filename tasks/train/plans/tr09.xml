<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Detour corner 1 of the shortest path around the no-fly zones: (1.793, -2, 1.5) -->
      <FlyToCoordinates coordinates="1.793;-2;1.5"/>
      <!-- Detour corner 2 of the shortest path around the no-fly zones: (3.207, -2, 1.5) -->
      <FlyToCoordinates coordinates="3.207;-2;1.5"/>
      <!-- Detour corner 3 of the shortest path around the no-fly zones: (3.5, -1.707, 1.5) -->
      <FlyToCoordinates coordinates="3.5;-1.707;1.5"/>
      <!-- Fly to (4.5, 0, 1.5) -->
      <FlyToCoordinates coordinates="4.5;0;1.5"/>
      <!-- Land -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
