<!-- obstacle_wall (the paper's Movable Wall (probably)): transcribed from the authors' planner_tests@b442c44,
     data/box2d/planning_problems/obstacle_wall.yaml and worlds/free_world_6m_0s.yaml, by
     scripts/make_paper_scenes.py (edit that, not this file). Robot: the authors' claw,
     mjcf/robots/claw.xml, starting at their (0, 0, 0), nudge yaw + pi/2.
     Contact rule: objects may touch static obstacles, the robot may not (the authors' static_collisions_allowed: true, blacklist [robot]).
     Planner settings, the authors' but for goal_sample_target (scenes/README.md): p_rand=0.001 max_duration=0.9 shortcutters=naive goal_sample_target=unsolved; a config file or
     a param flag overrides them. nudge scene v1 (README "Scene conventions"); scenes/README.md,
     "The paper's scenarios", lists every value beside the authors'. -->
<mujoco model="paper_obstacle_wall">
  <include file="../../mjcf/table.xml"/>
  <include file="../../mjcf/robots/claw.xml"/>
  <custom>
    <numeric name="nudge_object_obstacle_contact" data="1"/>
    <text name="nudge_params" data="p_rand=0.001 max_duration=0.9 shortcutters=naive goal_sample_target=unsolved"/>
  </custom>
  <worldbody>
    <light pos="0.9 0.3 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.2, 2], y in [-0.2, 0.8] -->
    <site name="workspace" type="box" pos="0.9 0.3 0.001" size="1.1 0.5 0.001" rgba="0 0 1 0.05"/>
    <site name="goal_box_1" type="cylinder" pos="1.9 0.2 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <site name="goal_box_2" type="cylinder" pos="0.9 0.1 0.001" size="0.15 0.001" rgba="0 0.8 0 0.3"/>
    <!-- box_1: objects/box.yaml, 0.1 kg, ground friction 0.2; frame at its area centroid -->
    <body name="box_1" pos="0.77 0.27 0.03">
      <freejoint name="box_1_free"/>
      <geom name="box_1_0" class="object" type="box" pos="0 0 0" size="0.05 0.05 0.03" mass="0.1" friction="0.2 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
    </body>
    <!-- box_2: objects/box.yaml, 0.1 kg, ground friction 0.2; frame at its area centroid -->
    <body name="box_2" pos="1.74 0.37 0.03">
      <freejoint name="box_2_free"/>
      <geom name="box_2_0" class="object" type="box" pos="0 0 0" size="0.05 0.05 0.03" mass="0.1" friction="0.2 0.005 0.0001" rgba="0.9 0.6 0.1 1"/>
    </body>
    <!-- box_3: objects/box.yaml, 0.1 kg, ground friction 0.2; frame at its area centroid -->
    <body name="box_3" pos="1.9 0.37 0.03">
      <freejoint name="box_3_free"/>
      <geom name="box_3_0" class="object" type="box" pos="0 0 0" size="0.05 0.05 0.03" mass="0.1" friction="0.2 0.005 0.0001" rgba="0.6 0.3 0.8 1"/>
    </body>
    <!-- box_4: objects/box.yaml, 0.1 kg, ground friction 0.2; frame at its area centroid -->
    <body name="box_4" pos="1.72 0.194 0.03">
      <freejoint name="box_4_free"/>
      <geom name="box_4_0" class="object" type="box" pos="0 0 0" size="0.05 0.05 0.03" mass="0.1" friction="0.2 0.005 0.0001" rgba="0.1 0.6 0.8 1"/>
    </body>
    <!-- box_5: objects/box.yaml, 0.1 kg, ground friction 0.2; frame at its area centroid -->
    <body name="box_5" pos="1.72 0.02 0.03">
      <freejoint name="box_5_free"/>
      <geom name="box_5_0" class="object" type="box" pos="0 0 0" size="0.05 0.05 0.03" mass="0.1" friction="0.2 0.005 0.0001" rgba="0.8 0.8 0.2 1"/>
    </body>
    <!-- box_6: objects/box.yaml, 0.1 kg, ground friction 0.2; frame at its area centroid -->
    <body name="box_6" pos="1.89 0.02 0.03">
      <freejoint name="box_6_free"/>
      <geom name="box_6_0" class="object" type="box" pos="0 0 0" size="0.05 0.05 0.03" mass="0.1" friction="0.2 0.005 0.0001" rgba="0.5 0.5 0.5 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 1.570796  0.77 0.27 0.03 0.877583 0 0 -0.479426  1.74 0.37 0.03 1 0 0 0  1.9 0.37 0.03 1 0 0 0  1.72 0.194 0.03 1 0 0 0  1.72 0.02 0.03 1 0 0 0  1.89 0.02 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
