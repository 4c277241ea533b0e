<!-- slalom_disk: the slalom problem (scenes/slalom.xml) with the round pusher
     mjcf/robots/disk.xml (radius 5 cm) instead of the gripper, for the paper's "different robot
     shape": the same walls, box and goal. The disk starts 1 cm behind the box. Its learned
     guidance is models/disk/. nudge scene v1 (README "Scene conventions"). -->
<mujoco model="slalom_disk">
  <include file="../mjcf/table.xml"/>
  <worldbody>
    <light pos="0.55 0.25 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.6, 1.7], y in [-0.3, 0.8] -->
    <site name="workspace" type="box" pos="0.55 0.25 0.001" size="1.15 0.55 0.001" rgba="0 0 1 0.05"/>
    <!-- walls reach 5 cm past the workspace edge, so nothing passes round their ends -->
    <geom name="wall_bottom" class="wall" pos="0.2 0.05 0.05" size="0.025 0.4 0.05"/>
    <geom name="wall_top" class="wall" pos="0.85 0.45 0.05" size="0.025 0.4 0.05"/>
    <site name="goal_box" type="cylinder" pos="1.4 0 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <include file="../mjcf/robots/disk.xml"/>
    <body name="box" pos="-0.4 0 0.03">
      <freejoint name="box_free"/>
      <geom name="box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.5 0.005 0.0001"/>
    </body>
  </worldbody>
  <include file="../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="-0.51 0 0  -0.4 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
