<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Around the box's left side (box y from -0.5 to 0.5), 0.3 m clear of it -->
      <FlyToCoordinates coordinates="0;1.1;1.2"/>
      <FlyToCoordinates coordinates="2.5;1.1;1.2"/>
      <FlyToCoordinates coordinates="2.5;0;1.2"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
