<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.3"/>
      <!-- Turn on the spot until the frame is in view, then locate it -->
      <FindFrame step_deg="40"/>
      <RetryUntilSuccessful num_attempts="3">
        <ForwardDetectFrame FramePosition="{frame_position}"/>
      </RetryUntilSuccessful>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
