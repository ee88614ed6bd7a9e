<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.25"/>
      <FindFrame step_deg="40"/>
      <ForwardDetectFrame FramePosition="{frame_position}"/>
      <!-- Flaw: flies towards the frame but lands in front of it (never crosses) -->
      <MoveForward MoveForward_distance="0.5"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
