<!-- abc (the paper's ABC): transcribed from the authors' planner_tests@b442c44,
     data/box2d/planning_problems/kth.yaml and worlds/kth_world.yaml, by
     scripts/make_paper_scenes.py (edit that, not this file). Robot: the authors' claw,
     mjcf/robots/claw.xml, starting at their (0, 0, 0), nudge yaw + pi/2.
     Contact rule: an action is invalid when the robot or any object touches a static obstacle (the authors' static_collisions_allowed: false).
     Planner settings, the authors' but for goal_sample_target (scenes/README.md): p_rand=0.001 max_duration=0.9 shortcutters=naive goal_sample_target=unsolved; a config file or
     a param flag overrides them. nudge scene v1 (README "Scene conventions"); scenes/README.md,
     "The paper's scenarios", lists every value beside the authors'. -->
<mujoco model="paper_abc">
  <include file="../../mjcf/table.xml"/>
  <include file="../../mjcf/robots/claw.xml"/>
  <asset>
    <mesh name="box_1_1" vertex="-0.024483 -0.02 -0.03 -0.004483 -0.02 -0.03 0.005517 -0.035 -0.03 0.005517 -0.05 -0.03 -0.004483 -0.05 -0.03 -0.024483 -0.02 0.03 -0.004483 -0.02 0.03 0.005517 -0.035 0.03 0.005517 -0.05 0.03 -0.004483 -0.05 0.03"/>
    <mesh name="box_1_2" vertex="0.035517 -0.02 -0.03 0.015517 -0.02 -0.03 0.005517 -0.035 -0.03 0.005517 -0.05 -0.03 0.015517 -0.05 -0.03 0.035517 -0.02 0.03 0.015517 -0.02 0.03 0.005517 -0.035 0.03 0.005517 -0.05 0.03 0.015517 -0.05 0.03"/>
    <mesh name="box_1_3" vertex="-0.024483 0.02 -0.03 -0.004483 0.02 -0.03 0.005517 0.035 -0.03 0.005517 0.05 -0.03 -0.004483 0.05 -0.03 -0.024483 0.02 0.03 -0.004483 0.02 0.03 0.005517 0.035 0.03 0.005517 0.05 0.03 -0.004483 0.05 0.03"/>
    <mesh name="box_1_4" vertex="0.035517 0.02 -0.03 0.015517 0.02 -0.03 0.005517 0.035 -0.03 0.005517 0.05 -0.03 0.015517 0.05 -0.03 0.035517 0.02 0.03 0.015517 0.02 0.03 0.005517 0.035 0.03 0.005517 0.05 0.03 0.015517 0.05 0.03"/>
    <mesh name="box_2_0" vertex="-0.05 -0.046838 -0.03 -0.01 0.053162 -0.03 0 0.053162 -0.03 0 0.033162 -0.03 -0.03 -0.046838 -0.03 -0.05 -0.046838 0.03 -0.01 0.053162 0.03 0 0.053162 0.03 0 0.033162 0.03 -0.03 -0.046838 0.03"/>
    <mesh name="box_2_1" vertex="0.05 -0.046838 -0.03 0.01 0.053162 -0.03 0 0.053162 -0.03 0 0.033162 -0.03 0.03 -0.046838 -0.03 0.05 -0.046838 0.03 0.01 0.053162 0.03 0 0.053162 0.03 0 0.033162 0.03 0.03 -0.046838 0.03"/>
    <mesh name="box_2_2" vertex="-0.02 -0.006838 -0.03 -0.01 0.003162 -0.03 0.01 0.003162 -0.03 0.02 -0.006838 -0.03 -0.02 -0.006838 0.03 -0.01 0.003162 0.03 0.01 0.003162 0.03 0.02 -0.006838 0.03"/>
    <mesh name="box_3_1" vertex="0.000286 -0.05 -0.03 0.020286 -0.04 -0.03 0.030286 -0.025 -0.03 0.020286 -0.025 -0.03 0.000286 -0.035 -0.03 0.000286 -0.05 0.03 0.020286 -0.04 0.03 0.030286 -0.025 0.03 0.020286 -0.025 0.03 0.000286 -0.035 0.03"/>
    <mesh name="box_3_2" vertex="0.000286 0 -0.03 0.020286 0.01 -0.03 0.030286 0.025 -0.03 0.020286 0.025 -0.03 0.000286 0.015 -0.03 0.000286 0 0.03 0.020286 0.01 0.03 0.030286 0.025 0.03 0.020286 0.025 0.03 0.000286 0.015 0.03"/>
    <mesh name="box_3_3" vertex="0.000286 0 -0.03 0.020286 -0.01 -0.03 0.030286 -0.025 -0.03 0.020286 -0.025 -0.03 0.000286 -0.015 -0.03 0.000286 0 0.03 0.020286 -0.01 0.03 0.030286 -0.025 0.03 0.020286 -0.025 0.03 0.000286 -0.015 0.03"/>
    <mesh name="box_3_4" vertex="0.000286 0.05 -0.03 0.020286 0.04 -0.03 0.030286 0.025 -0.03 0.020286 0.025 -0.03 0.000286 0.035 -0.03 0.000286 0.05 0.03 0.020286 0.04 0.03 0.030286 0.025 0.03 0.020286 0.025 0.03 0.000286 0.035 0.03"/>
  </asset>
  <custom>
    <numeric name="nudge_object_obstacle_contact" data="0"/>
    <text name="nudge_params" data="p_rand=0.001 max_duration=0.9 shortcutters=naive goal_sample_target=unsolved"/>
  </custom>
  <worldbody>
    <light pos="0.9 0.3 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.2, 2], y in [-0.2, 0.8] -->
    <site name="workspace" type="box" pos="0.9 0.3 0.001" size="1.1 0.5 0.001" rgba="0 0 1 0.05"/>
    <site name="goal_box_1" type="cylinder" pos="1.5 0.3 0.001" size="0.15 0.001" rgba="0 0.8 0 0.3"/>
    <site name="goal_box_2" type="cylinder" pos="0.5 0.3 0.001" size="0.15 0.001" rgba="0 0.8 0 0.3"/>
    <site name="goal_box_3" type="cylinder" pos="1 0.3 0.001" size="0.15 0.001" rgba="0 0.8 0 0.3"/>
    <!-- box_1: objects/cletter.yaml, 0.2 kg, ground friction 0.1; frame at its area centroid -->
    <body name="box_1" pos="0.5 0.45 0.03">
      <freejoint name="box_1_free"/>
      <geom name="box_1_0" class="object" type="box" pos="-0.014483 0 0" size="0.01 0.02 0.03" mass="0.055172" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="box_1_1" class="object" type="mesh" mesh="box_1_1" mass="0.036207" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="box_1_2" class="object" type="mesh" mesh="box_1_2" mass="0.036207" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="box_1_3" class="object" type="mesh" mesh="box_1_3" mass="0.036207" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="box_1_4" class="object" type="mesh" mesh="box_1_4" mass="0.036207" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
    </body>
    <!-- box_2: objects/aletter.yaml, 0.05 kg, ground friction 0.1; frame at its area centroid -->
    <body name="box_2" pos="1 0.45 0.03">
      <freejoint name="box_2_free"/>
      <geom name="box_2_0" class="object" type="mesh" mesh="box_2_0" mass="0.023077" friction="0.1 0.005 0.0001" rgba="0.9 0.6 0.1 1"/>
      <geom name="box_2_1" class="object" type="mesh" mesh="box_2_1" mass="0.023077" friction="0.1 0.005 0.0001" rgba="0.9 0.6 0.1 1"/>
      <geom name="box_2_2" class="object" type="mesh" mesh="box_2_2" mass="0.003846" friction="0.1 0.005 0.0001" rgba="0.9 0.6 0.1 1"/>
    </body>
    <!-- box_3: objects/bletter.yaml, 0.1 kg, ground friction 0.3; frame at its area centroid -->
    <body name="box_3" pos="1.5 0.45 0.03">
      <freejoint name="box_3_free"/>
      <geom name="box_3_0" class="object" type="box" pos="-0.009714 0 0" size="0.01 0.05 0.03" mass="0.057143" friction="0.3 0.005 0.0001" rgba="0.6 0.3 0.8 1"/>
      <geom name="box_3_1" class="object" type="mesh" mesh="box_3_1" mass="0.010714" friction="0.3 0.005 0.0001" rgba="0.6 0.3 0.8 1"/>
      <geom name="box_3_2" class="object" type="mesh" mesh="box_3_2" mass="0.010714" friction="0.3 0.005 0.0001" rgba="0.6 0.3 0.8 1"/>
      <geom name="box_3_3" class="object" type="mesh" mesh="box_3_3" mass="0.010714" friction="0.3 0.005 0.0001" rgba="0.6 0.3 0.8 1"/>
      <geom name="box_3_4" class="object" type="mesh" mesh="box_3_4" mass="0.010715" friction="0.3 0.005 0.0001" rgba="0.6 0.3 0.8 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 1.570796  0.5 0.45 0.03 1 0 0 0  1 0.45 0.03 1 0 0 0  1.5 0.45 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
