<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <TakeOff takeoff_target="0;0;1.2"/>
      <!-- Flaw: looks only below the start -->
      <DownDetect2D classtype="landing_mark" DownObjPosition="{mark}"/>
      <Land/>
    </Sequence>
  </BehaviorTree>
</root>
