<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.0"/>
      <!-- Look ahead first; otherwise turn left in 45-degree steps and look again -->
      <Fallback>
        <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
        <RetryUntilSuccessful num_attempts="8">
          <Sequence>
            <TurnLeft turn_attitude="45"/>
            <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
          </Sequence>
        </RetryUntilSuccessful>
      </Fallback>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
