<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.25"/>
      <!-- Search by turning, then locate the frame and its orientation -->
      <FindFrame step_deg="40"/>
      <RetryUntilSuccessful num_attempts="3">
        <ForwardDetectFrame FramePosition="{frame_position}" FrameApproach="{frame_approach}" FrameExit="{frame_exit}"/>
      </RetryUntilSuccessful>
      <!-- Line up 1 m before the opening on its normal, look again from close by -->
      <FlyToCoordinates coordinates="{frame_approach}"/>
      <ForceSuccess>
        <Sequence>
          <ForwardDetectFrame FramePosition="{frame_position}" FrameApproach="{frame_approach}" FrameExit="{frame_exit}"/>
          <FlyToCoordinates coordinates="{frame_approach}"/>
        </Sequence>
      </ForceSuccess>
      <!-- Cross head-on -->
      <FlyToCoordinates coordinates="{frame_exit}"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
