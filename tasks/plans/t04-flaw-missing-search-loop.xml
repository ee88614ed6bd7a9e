<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.0"/>
      <!-- Flaw: looks only straight ahead -->
      <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
