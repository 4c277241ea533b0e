<!-- Calibration push for the paper scenes (scenes/README.md, "The paper's scenarios"): the
     authors' object bletter.yaml alone, its back 5 mm in front of the claw's palm. Not a planning
     problem (no goal). Written by scripts/make_paper_scenes.py. -->
<mujoco model="paper_push_b_letter">
  <include file="../../mjcf/table.xml"/>
  <include file="../../mjcf/robots/claw.xml"/>
  <asset>
    <mesh name="b_letter_1" vertex="0.000286 -0.05 -0.03 0.020286 -0.04 -0.03 0.030286 -0.025 -0.03 0.020286 -0.025 -0.03 0.000286 -0.035 -0.03 0.000286 -0.05 0.03 0.020286 -0.04 0.03 0.030286 -0.025 0.03 0.020286 -0.025 0.03 0.000286 -0.035 0.03"/>
    <mesh name="b_letter_2" vertex="0.000286 0 -0.03 0.020286 0.01 -0.03 0.030286 0.025 -0.03 0.020286 0.025 -0.03 0.000286 0.015 -0.03 0.000286 0 0.03 0.020286 0.01 0.03 0.030286 0.025 0.03 0.020286 0.025 0.03 0.000286 0.015 0.03"/>
    <mesh name="b_letter_3" vertex="0.000286 0 -0.03 0.020286 -0.01 -0.03 0.030286 -0.025 -0.03 0.020286 -0.025 -0.03 0.000286 -0.015 -0.03 0.000286 0 0.03 0.020286 -0.01 0.03 0.030286 -0.025 0.03 0.020286 -0.025 0.03 0.000286 -0.015 0.03"/>
    <mesh name="b_letter_4" vertex="0.000286 0.05 -0.03 0.020286 0.04 -0.03 0.030286 0.025 -0.03 0.020286 0.025 -0.03 0.000286 0.035 -0.03 0.000286 0.05 0.03 0.020286 0.04 0.03 0.030286 0.025 0.03 0.020286 0.025 0.03 0.000286 0.035 0.03"/>
  </asset>
  <custom>
    <numeric name="nudge_object_obstacle_contact" data="1"/>
  </custom>
  <worldbody>
    <light pos="1 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.5, 2.5], y in [-0.6, 0.6] -->
    <site name="workspace" type="box" pos="1 0 0.001" size="1.5 0.6 0.001" rgba="0 0 1 0.05"/>

    <!-- b_letter: objects/bletter.yaml, 0.1 kg, ground friction 0.3; frame at its area centroid -->
    <body name="b_letter" pos="0.023986 0 0.03">
      <freejoint name="b_letter_free"/>
      <geom name="b_letter_0" class="object" type="box" pos="-0.009714 0 0" size="0.01 0.05 0.03" mass="0.057143" friction="0.3 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="b_letter_1" class="object" type="mesh" mesh="b_letter_1" mass="0.010714" friction="0.3 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="b_letter_2" class="object" type="mesh" mesh="b_letter_2" mass="0.010714" friction="0.3 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="b_letter_3" class="object" type="mesh" mesh="b_letter_3" mass="0.010714" friction="0.3 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="b_letter_4" class="object" type="mesh" mesh="b_letter_4" mass="0.010715" friction="0.3 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.023986 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
