<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Align in front of the briefed frame: (0.8, 0, 1.5) -->
      <FlyToCoordinates coordinates="0.8;0;1.5"/>
      <!-- Detect the frame ahead (briefed near (2, 0, 0)); if not seen, sweep the heading -->
      <Fallback>
        <RetryUntilSuccessful num_attempts="3">
          <ForwardDetectFrame ForwardDetectFrameData="{frame_forward_detect_frame_data}" FramePosition="{frame_position}"/>
        </RetryUntilSuccessful>
        <RetryUntilSuccessful num_attempts="9">
          <Fallback>
            <ForwardDetectFrame ForwardDetectFrameData="{frame_forward_detect_frame_data}" FramePosition="{frame_position}"/>
            <ForceFailure>
              <TurnLeft turn_attitude="45"/>
            </ForceFailure>
          </Fallback>
        </RetryUntilSuccessful>
      </Fallback>
      <!-- Fly to the detected frame centre {frame_position} (its height sets the altitude) -->
      <FlyToCoordinates coordinates="{frame_position}"/>
      <!-- Continue 1 m forward through the opening -->
      <MoveForward MoveForward_distance="1"/>
      <!-- Land -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
