<!-- Calibration push for the paper scenes (scenes/README.md, "The paper's scenarios"): the
     authors' object box.yaml alone, its back 5 mm in front of the claw's palm. Not a planning
     problem (no goal). Written by scripts/make_paper_scenes.py. -->
<mujoco model="paper_push_box">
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

    <!-- box: objects/box.yaml, 0.1 kg, ground friction 0.2; frame at its area centroid -->
    <body name="box" pos="0.054271 0 0.03">
      <freejoint name="box_free"/>
      <geom name="box_0" class="object" type="box" pos="0 0 0" size="0.05 0.05 0.03" mass="0.1" friction="0.2 0.005 0.0001" rgba="0.2 0.7 0.3 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.054271 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
