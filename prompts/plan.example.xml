<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Look for the frame ahead; try up to 5 times until it is detected -->
      <RetryUntilSuccessful num_attempts="5">
        <ForwardDetectFrame FramePosition="{frame_position}"/>
      </RetryUntilSuccessful>
      <!-- Fly to the detected frame centre, read from the blackboard -->
      <FlyToCoordinates coordinates="{frame_position}"/>
      <!-- Continue 1 m forward to pass through the frame -->
      <MoveForward MoveForward_distance="1"/>
      <!-- Land -->
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
