<!-- abc (the paper's three-object problem "ABC"): three targets A, B, C with different mass,
     friction and shape on an open table; goals of radius 0.15. They start in a column on the
     left (bottom to top A, B, C) and must be rearranged: A goes to the top right, C to the
     bottom right, B to the middle, so A's and C's paths cross.
       box_a:        0.1 x 0.1 x 0.06 m box, 0.1 kg, floor friction 0.5   -> goal (1.7, 0.6)
       cylinder_b:   radius 0.05, height 0.06 m, 0.6 kg, friction 0.6     -> goal (1.2, 0.3)
       wide_box_c:   0.2 x 0.1 x 0.06 m box (long side along x), 0.3 kg,
                     friction 0.15 (slippery)                             -> goal (1.7, 0.0)
     The robot starts 5 mm behind box_a.
     nudge scene v1 (README "Scene conventions"). -->
<mujoco model="abc">
  <include file="../mjcf/table.xml"/>
  <worldbody>
    <light pos="0.9 0.3 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.2, 2.0], y in [-0.2, 0.8] -->
    <site name="workspace" type="box" pos="0.9 0.3 0.001" size="1.1 0.5 0.001" rgba="0 0 1 0.05"/>
    <site name="goal_box_a" type="cylinder" pos="1.7 0.6 0.001" size="0.15 0.001" rgba="0.2 0.7 0.3 0.3"/>
    <site name="goal_cylinder_b" type="cylinder" pos="1.2 0.3 0.001" size="0.15 0.001" rgba="0.45 0.35 0.25 0.3"/>
    <site name="goal_wide_box_c" type="cylinder" pos="1.7 0 0.001" size="0.15 0.001" rgba="0.3 0.75 0.95 0.3"/>
    <include file="../mjcf/robots/gripper.xml"/>
    <body name="box_a" pos="0.3 0 0.03">
      <freejoint name="box_a_free"/>
      <geom name="box_a_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.1" friction="0.5 0.005 0.0001"/>
    </body>
    <body name="cylinder_b" pos="0.3 0.3 0.03">
      <freejoint name="cylinder_b_free"/>
      <geom name="cylinder_b_geom" class="object" type="cylinder" size="0.05 0.03" mass="0.6" friction="0.6 0.005 0.0001" rgba="0.45 0.35 0.25 1"/>
    </body>
    <body name="wide_box_c" pos="0.3 0.6 0.03">
      <freejoint name="wide_box_c_free"/>
      <geom name="wide_box_c_geom" class="object" type="box" size="0.1 0.05 0.03" mass="0.3" friction="0.15 0.005 0.0001" rgba="0.3 0.75 0.95 1"/>
    </body>
  </worldbody>
  <include file="../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0.225 0 0  0.3 0 0.03 1 0 0 0  0.3 0.3 0.03 1 0 0 0  0.3 0.6 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
