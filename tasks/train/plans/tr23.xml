<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Line up before the cylinder at 1.2 m height: (1.47, -0.294, 1.2) -->
      <FlyToCoordinates coordinates="1.47;-0.294;1.2"/>
      <!-- Pass over the cylinder at 1.2 m: (2.5, -0.5, 1.2) -->
      <FlyToCoordinates coordinates="2.5;-0.5;1.2"/>
      <!-- Continue past it: (3.53, -0.706, 1.2) -->
      <FlyToCoordinates coordinates="3.53;-0.706;1.2"/>
      <!-- Land -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
