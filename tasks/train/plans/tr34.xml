<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <!-- Take off to 1.5 m above the start point -->
      <TakeOff takeoff_target="0;0;1.5"/>
      <!-- Search for the landing mark with the down camera: look here, then fly a lawn-mower grid (35 waypoints, 1.5 m apart, nearest first, outside the no-fly zones) until it is detected, then land on it from there -->
      <Fallback>
        <Sequence>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="1.5;2.207;1.5"/>
          <FlyToCoordinates coordinates="1.793;2.5;1.5"/>
          <FlyToCoordinates coordinates="3.3;3.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="4.8;3.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="4.8;1.8;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="4.8;0.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="4.8;-1.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="4.8;-2.7;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="4.8;-4.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="3.3;-2.7;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="1.8;-2.7;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="0.3;-1.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-1.2;-1.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-1.2;0.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-1.2;1.8;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="0.3;1.8;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="0.3;3.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-1.2;3.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-2.7;3.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-2.7;1.8;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-2.7;0.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-2.7;-1.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-2.7;-2.7;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-1.2;-2.7;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="0.3;-2.7;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="0.3;-4.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-1.2;-4.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-2.7;-4.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-4.2;-4.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-4.2;-2.7;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-4.2;-1.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-4.2;0.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-4.2;1.8;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="-4.2;3.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="1.8;3.3;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="1.5;2.207;1.5"/>
          <FlyToCoordinates coordinates="1.5;-1.207;1.5"/>
          <FlyToCoordinates coordinates="1.8;-4.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
        <Sequence>
          <FlyToCoordinates coordinates="3.3;-4.2;1.5"/>
          <DownDetect2D classtype="landing_mark" DownObjData="{landing_mark_down_obj_data}" DownObjPosition="{landing_mark_position}"/>
          <RetryUntilSuccessful num_attempts="2">
            <HLand classtype="landing_mark"/>
          </RetryUntilSuccessful>
        </Sequence>
      </Fallback>
    </Sequence>
  </BehaviorTree>
</root>
