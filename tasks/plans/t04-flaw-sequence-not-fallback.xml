<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.0"/>
      <!-- Flaw: Sequence where a Fallback is needed: the first failed look aborts the search -->
      <Sequence>
        <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
        <RetryUntilSuccessful num_attempts="8">
          <Sequence>
            <TurnLeft turn_attitude="45"/>
            <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
          </Sequence>
        </RetryUntilSuccessful>
      </Sequence>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
