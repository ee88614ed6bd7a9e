<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.3"/>
      <!-- Flaw: no search; the frame is usually not straight ahead -->
      <ForwardDetectFrame FramePosition="{frame_position}"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
