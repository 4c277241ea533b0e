<!-- two_boxes_wall: a light, slippery box and a heavy, grippy one, with a wall between the
     start and the goals. Both are targets. nudge scene v1 (see README "Scene conventions"). -->
<mujoco model="two_boxes_wall">
  <include file="../mjcf/table.xml"/>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <site name="workspace" type="box" pos="0.55 0.1 0.001" size="1.1 0.7 0.001" rgba="0 0 1 0.05"/>
    <geom name="wall" class="wall" pos="0.8 0.0 0.05" size="0.03 0.25 0.05"/>
    <site name="goal_light_box" type="cylinder" pos="1.3 0.35 0.001" size="0.15 0.001" rgba="0 0.8 0 0.3"/>
    <site name="goal_heavy_box" type="box" pos="1.3 -0.3 0.001" size="0.12 0.12 0.001" rgba="0 0.5 0.8 0.3"/>
    <include file="../mjcf/robots/gripper.xml"/>
    <body name="light_box" pos="0.35 0.3 0.03">
      <freejoint/>
      <geom name="light_box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.1" friction="0.15 0.005 0.0001"/>
    </body>
    <body name="heavy_box" pos="0.35 -0.25 0.03">
      <freejoint/>
      <geom name="heavy_box_geom" class="object" type="cylinder" size="0.05 0.03" mass="0.6" friction="0.8 0.005 0.0001" rgba="0.2 0.5 0.8 1"/>
    </body>
  </worldbody>
  <include file="../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.35 0.3 0.03 1 0 0 0  0.35 -0.25 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
