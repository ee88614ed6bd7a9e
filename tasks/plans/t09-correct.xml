<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Locate the frame ahead, fly to the centre of its opening, then through -->
      <RetryUntilSuccessful num_attempts="3">
        <ForwardDetectFrame FramePosition="{frame_position}"/>
      </RetryUntilSuccessful>
      <FlyToCoordinates coordinates="{frame_position}"/>
      <MoveForward MoveForward_distance="1.0"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
