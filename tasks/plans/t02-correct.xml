<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off at the first corner of the square -->
      <TakeOff takeoff_target="0;0;1.2"/>
      <FlyToCoordinates coordinates="2;0;1.2"/>
      <FlyToCoordinates coordinates="2;2;1.2"/>
      <FlyToCoordinates coordinates="0;2;1.2"/>
      <!-- Close the loop -->
      <FlyToCoordinates coordinates="0;0;1.2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
