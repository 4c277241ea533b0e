<!-- slalom_cylinder: the slalom's walls and goal with an object no shipped scene has, inside the
     learned models' training ranges (half-extents 0.03-0.08 m, 0.05-1 kg, friction 0.05-1): a
     heavy, low-friction cylinder, r 0.06 m, 0.8 kg, floor friction 0.25. It checks that learned
     guidance holds on objects the models were not tuned on (BENCHMARKS.md §3). The robot starts
     5 mm behind it. nudge scene v1 (README "Scene conventions"). -->
<mujoco model="slalom_cylinder">
  <include file="../mjcf/table.xml"/>
  <worldbody>
    <light pos="0.55 0.25 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.6, 1.7], y in [-0.3, 0.8] -->
    <site name="workspace" type="box" pos="0.55 0.25 0.001" size="1.15 0.55 0.001" rgba="0 0 1 0.05"/>
    <!-- walls reach 5 cm past the workspace edge, so nothing passes round their ends -->
    <geom name="wall_bottom" class="wall" pos="0.2 0.05 0.05" size="0.025 0.4 0.05"/>
    <geom name="wall_top" class="wall" pos="0.85 0.45 0.05" size="0.025 0.4 0.05"/>
    <site name="goal_cylinder" type="cylinder" pos="1.4 0 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <include file="../mjcf/robots/gripper.xml"/>
    <body name="cylinder" pos="-0.4 0 0.03">
      <freejoint name="cylinder_free"/>
      <geom name="cylinder_geom" class="object" type="cylinder" size="0.06 0.03" mass="0.8" friction="0.25 0.005 0.0001"/>
    </body>
  </worldbody>
  <include file="../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="-0.485 0 0  -0.4 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
