<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Go to the first corner 1 of the 2 m square around (1, 1): (0, 0, 1.5) -->
      <FlyToCoordinates coordinates="0;0;1.5"/>
      <!-- Corner 2 of the 2 m square: (2, 0, 1.5) -->
      <FlyToCoordinates coordinates="2;0;1.5"/>
      <!-- Corner 3 of the 2 m square: (2, 2, 1.5) -->
      <FlyToCoordinates coordinates="2;2;1.5"/>
      <!-- Corner 4 of the 2 m square: (0, 2, 1.5) -->
      <FlyToCoordinates coordinates="0;2;1.5"/>
      <!-- Close the 2 m square: back to (0, 0, 1.5) -->
      <FlyToCoordinates coordinates="0;0;1.5"/>
      <!-- Land -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
