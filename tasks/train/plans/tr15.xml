<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Search for the balloon: a full yaw sweep in 45 degree steps here, then the same sweep at 4 waypoints across the room until it is detected -->
      <Fallback>
        <RetryUntilSuccessful num_attempts="9">
          <Fallback>
            <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
            <ForceFailure>
              <TurnLeft turn_attitude="45"/>
            </ForceFailure>
          </Fallback>
        </RetryUntilSuccessful>
        <Sequence>
          <FlyToCoordinates coordinates="-2.25;-2.5;1.5"/>
          <RetryUntilSuccessful num_attempts="9">
            <Fallback>
              <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
              <ForceFailure>
                <TurnLeft turn_attitude="45"/>
              </ForceFailure>
            </Fallback>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-2.25;2.5;1.5"/>
          <RetryUntilSuccessful num_attempts="9">
            <Fallback>
              <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
              <ForceFailure>
                <TurnLeft turn_attitude="45"/>
              </ForceFailure>
            </Fallback>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="3.25;2.5;1.5"/>
          <RetryUntilSuccessful num_attempts="9">
            <Fallback>
              <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
              <ForceFailure>
                <TurnLeft turn_attitude="45"/>
              </ForceFailure>
            </Fallback>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="3.25;-2.5;1.5"/>
          <RetryUntilSuccessful num_attempts="9">
            <Fallback>
              <ForwardDetectBalloon BalloonPosition="{balloon_position}"/>
              <ForceFailure>
                <TurnLeft turn_attitude="45"/>
              </ForceFailure>
            </Fallback>
          </RetryUntilSuccessful>
        </Sequence>
      </Fallback>
      <!-- Land -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
