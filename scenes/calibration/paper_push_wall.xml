<!-- Calibration push for the paper scenes (scenes/README.md, "The paper's scenarios"): the
     authors' object wall.yaml alone, its back 5 mm in front of the claw's palm. Not a planning
     problem (no goal). Written by scripts/make_paper_scenes.py. -->
<mujoco model="paper_push_wall">
  <include file="../../mjcf/table.xml"/>
  <include file="../../mjcf/robots/claw.xml"/>
  <custom>
    <numeric name="nudge_object_obstacle_contact" data="1"/>
  </custom>
  <worldbody>
    <light pos="1 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.5, 2.5], y in [-0.6, 0.6] -->
    <site name="workspace" type="box" pos="1 0 0.001" size="1.5 0.6 0.001" rgba="0 0 1 0.05"/>

    <!-- wall: objects/wall.yaml, 0.1 kg, ground friction 0.4; frame at its area centroid -->
    <body name="wall" pos="0.204271 0 0.03">
      <freejoint name="wall_free"/>
      <geom name="wall_0" class="object" type="box" pos="0 0 0" size="0.2 0.025 0.03" mass="0.1" friction="0.4 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.204271 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
