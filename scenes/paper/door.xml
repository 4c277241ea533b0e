<!-- door (the paper's Movable Wall (possibly)): transcribed from the authors' planner_tests@b442c44,
     data/box2d/planning_problems/door.yaml and worlds/door_world_2m_3s_hand.yaml, by
     scripts/make_paper_scenes.py (edit that, not this file). Robot: the authors' claw,
     mjcf/robots/claw.xml, starting at their (-0.7, 0, 0), nudge yaw + pi/2.
     Contact rule: objects may touch static obstacles, the robot may not (the authors' static_collisions_allowed: true, blacklist [robot]).
     Planner settings, the authors' but for goal_sample_target (scenes/README.md): p_rand=0.001 max_duration=0.9 shortcutters=naive goal_sample_target=unsolved; a config file or
     a param flag overrides them. nudge scene v1 (README "Scene conventions"); scenes/README.md,
     "The paper's scenarios", lists every value beside the authors'. -->
<mujoco model="paper_door">
  <include file="../../mjcf/table.xml"/>
  <include file="../../mjcf/robots/claw.xml"/>
  <custom>
    <numeric name="nudge_object_obstacle_contact" data="1"/>
    <text name="nudge_params" data="p_rand=0.001 max_duration=0.9 shortcutters=naive goal_sample_target=unsolved"/>
  </custom>
  <worldbody>
    <light pos="0.5 0.25 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-1, 2], y in [-0.3, 0.8] -->
    <site name="workspace" type="box" pos="0.5 0.25 0.001" size="1.5 0.55 0.001" rgba="0 0 1 0.05"/>
    <geom name="wall_1" class="wall" pos="1.57 0.425 0.05" quat="1 0 0 0" size="0.2 0.025 0.05"/>
    <geom name="wall_2" class="wall" pos="1.795159 0.23002 0.05" quat="0.707388 0 0 0.706825" size="0.2 0.025 0.05"/>
    <geom name="wall_3" class="wall" pos="1.57 0.065 0.05" quat="1 0 0 0" size="0.2 0.025 0.05"/>
    <site name="goal_box" type="cylinder" pos="1.6 0.25 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <!-- box: objects/box.yaml, 0.1 kg, ground friction 0.2; frame at its area centroid -->
    <body name="box" pos="-0.3 0.2 0.03">
      <freejoint name="box_free"/>
      <geom name="box_0" class="object" type="box" pos="0 0 0" size="0.05 0.05 0.03" mass="0.1" friction="0.2 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
    </body>
    <!-- movable_wall: objects/wall.yaml, 0.1 kg, ground friction 0.4; frame at its area centroid -->
    <body name="movable_wall" pos="1.34 0.2 0.03">
      <freejoint name="movable_wall_free"/>
      <geom name="movable_wall_0" class="object" type="box" pos="0 0 0" size="0.2 0.025 0.03" mass="0.1" friction="0.4 0.005 0.0001" rgba="0.9 0.6 0.1 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="-0.7 0 1.570796  -0.3 0.2 0.03 0.877583 0 0 -0.479426  1.34 0.2 0.03 0.707388 0 0 0.706825"/>
  </keyframe>
</mujoco>
