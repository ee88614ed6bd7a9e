<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <FlyToCoordinates coordinates="0;-0.8;1.5"/>
      <FlyToCoordinates coordinates="3;-0.8;2.0"/>
      <!-- Flaw: lands in the middle of the area without looking for the mark -->
      <FlyToCoordinates coordinates="4;1.5;2.0"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
