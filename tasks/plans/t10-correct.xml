<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.25"/>
      <!-- Search by turning, locate the frame, fly to its centre, then through -->
      <FindFrame step_deg="40"/>
      <RetryUntilSuccessful num_attempts="3">
        <ForwardDetectFrame FramePosition="{frame_position}"/>
      </RetryUntilSuccessful>
      <FlyToCoordinates coordinates="{frame_position}"/>
      <MoveForward MoveForward_distance="1.0"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
