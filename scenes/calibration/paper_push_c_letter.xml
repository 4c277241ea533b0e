<!-- Calibration push for the paper scenes (scenes/README.md, "The paper's scenarios"): the
     authors' object cletter.yaml alone, its back 5 mm in front of the claw's palm. Not a planning
     problem (no goal). Written by scripts/make_paper_scenes.py. -->
<mujoco model="paper_push_c_letter">
  <include file="../../mjcf/table.xml"/>
  <include file="../../mjcf/robots/claw.xml"/>
  <asset>
    <mesh name="c_letter_1" vertex="-0.024483 -0.02 -0.03 -0.004483 -0.02 -0.03 0.005517 -0.035 -0.03 0.005517 -0.05 -0.03 -0.004483 -0.05 -0.03 -0.024483 -0.02 0.03 -0.004483 -0.02 0.03 0.005517 -0.035 0.03 0.005517 -0.05 0.03 -0.004483 -0.05 0.03"/>
    <mesh name="c_letter_2" vertex="0.035517 -0.02 -0.03 0.015517 -0.02 -0.03 0.005517 -0.035 -0.03 0.005517 -0.05 -0.03 0.015517 -0.05 -0.03 0.035517 -0.02 0.03 0.015517 -0.02 0.03 0.005517 -0.035 0.03 0.005517 -0.05 0.03 0.015517 -0.05 0.03"/>
    <mesh name="c_letter_3" vertex="-0.024483 0.02 -0.03 -0.004483 0.02 -0.03 0.005517 0.035 -0.03 0.005517 0.05 -0.03 -0.004483 0.05 -0.03 -0.024483 0.02 0.03 -0.004483 0.02 0.03 0.005517 0.035 0.03 0.005517 0.05 0.03 -0.004483 0.05 0.03"/>
    <mesh name="c_letter_4" vertex="0.035517 0.02 -0.03 0.015517 0.02 -0.03 0.005517 0.035 -0.03 0.005517 0.05 -0.03 0.015517 0.05 -0.03 0.035517 0.02 0.03 0.015517 0.02 0.03 0.005517 0.035 0.03 0.005517 0.05 0.03 0.015517 0.05 0.03"/>
  </asset>
  <custom>
    <numeric name="nudge_object_obstacle_contact" data="1"/>
  </custom>
  <worldbody>
    <light pos="1 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.5, 2.5], y in [-0.6, 0.6] -->
    <site name="workspace" type="box" pos="1 0 0.001" size="1.5 0.6 0.001" rgba="0 0 1 0.05"/>

    <!-- c_letter: objects/cletter.yaml, 0.2 kg, ground friction 0.1; frame at its area centroid -->
    <body name="c_letter" pos="0.028754 0 0.03">
      <freejoint name="c_letter_free"/>
      <geom name="c_letter_0" class="object" type="box" pos="-0.014483 0 0" size="0.01 0.02 0.03" mass="0.055172" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="c_letter_1" class="object" type="mesh" mesh="c_letter_1" mass="0.036207" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="c_letter_2" class="object" type="mesh" mesh="c_letter_2" mass="0.036207" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="c_letter_3" class="object" type="mesh" mesh="c_letter_3" mass="0.036207" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
      <geom name="c_letter_4" class="object" type="mesh" mesh="c_letter_4" mass="0.036207" friction="0.1 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.028754 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
