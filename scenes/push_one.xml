<!-- push_one: one box on an open table; push it into the goal disc 0.6 m ahead.
     nudge scene v1 (see README "Scene conventions"). -->
<mujoco model="push_one">
  <include file="../mjcf/table.xml"/>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <site name="workspace" type="box" pos="0.5 0 0.001" size="1.0 0.6 0.001" rgba="0 0 1 0.05"/>
    <site name="goal_box" type="cylinder" pos="1.0 0 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <include file="../mjcf/robots/gripper.xml"/>
    <body name="box" pos="0.4 0 0.03">
      <freejoint name="box_free"/>
      <geom name="box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.4 0.005 0.0001"/>
    </body>
  </worldbody>
  <include file="../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.4 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
