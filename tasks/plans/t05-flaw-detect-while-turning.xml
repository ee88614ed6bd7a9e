<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.3"/>
      <!-- Flaw: detection during a fast turn: every frame is motion-blurred -->
      <Parallel success_count="1" failure_count="1">
        <TurnLeft turn_attitude="179"/>
        <ForwardDetectFrame FramePosition="{frame_position}" timeout_s="3"/>
      </Parallel>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
