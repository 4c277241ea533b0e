<!-- Calibration push for the paper scenes (scenes/README.md, "The paper's scenarios"): the
     authors' object aletter.yaml alone, its back 5 mm in front of the claw's palm. Not a planning
     problem (no goal). Written by scripts/make_paper_scenes.py. -->
<mujoco model="paper_push_a_letter">
  <include file="../../mjcf/table.xml"/>
  <include file="../../mjcf/robots/claw.xml"/>
  <asset>
    <mesh name="a_letter_0" vertex="-0.05 -0.046838 -0.03 -0.01 0.053162 -0.03 0 0.053162 -0.03 0 0.033162 -0.03 -0.03 -0.046838 -0.03 -0.05 -0.046838 0.03 -0.01 0.053162 0.03 0 0.053162 0.03 0 0.033162 0.03 -0.03 -0.046838 0.03"/>
    <mesh name="a_letter_1" vertex="0.05 -0.046838 -0.03 0.01 0.053162 -0.03 0 0.053162 -0.03 0 0.033162 -0.03 0.03 -0.046838 -0.03 0.05 -0.046838 0.03 0.01 0.053162 0.03 0 0.053162 0.03 0 0.033162 0.03 0.03 -0.046838 0.03"/>
    <mesh name="a_letter_2" vertex="-0.02 -0.006838 -0.03 -0.01 0.003162 -0.03 0.01 0.003162 -0.03 0.02 -0.006838 -0.03 -0.02 -0.006838 0.03 -0.01 0.003162 0.03 0.01 0.003162 0.03 0.02 -0.006838 0.03"/>
  </asset>
  <custom>
    <numeric name="nudge_object_obstacle_contact" data="1"/>
  </custom>
  <worldbody>
    <light pos="1 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.5, 2.5], y in [-0.6, 0.6] -->
    <site name="workspace" type="box" pos="1 0 0.001" size="1.5 0.6 0.001" rgba="0 0 1 0.05"/>

    <!-- a_letter: objects/aletter.yaml, 0.05 kg, ground friction 0.1; frame at its area centroid -->
    <body name="a_letter" pos="0.054271 0 0.03">
      <freejoint name="a_letter_free"/>
      <geom name="a_letter_0" class="object" type="mesh" mesh="a_letter_0" mass="0.023077" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="a_letter_1" class="object" type="mesh" mesh="a_letter_1" mass="0.023077" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="a_letter_2" class="object" type="mesh" mesh="a_letter_2" mass="0.003846" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.054271 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
