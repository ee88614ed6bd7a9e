<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.25"/>
      <!-- Flaw: no search: fails when the frame starts out of view -->
      <ForwardDetectFrame FramePosition="{frame_position}"/>
      <FlyToCoordinates coordinates="{frame_position}"/>
      <MoveForward MoveForward_distance="1.0"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
