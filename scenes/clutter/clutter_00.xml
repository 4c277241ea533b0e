<!-- clutter_00: one target box among 0 movable clutter boxes, pushed from (0.3, 0) into the
     goal disc at (1.45, 0). Written by scripts/make_clutter_scenes.py with seed 1 (edit
     the script, not this file); scenes/README.md, "The clutter family". nudge scene v1. -->
<mujoco model="clutter_00">
  <include file="../../mjcf/table.xml"/>
  <worldbody>
    <light pos="0.75 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.45, 1.95], y in [-0.7, 0.7] -->
    <site name="workspace" type="box" pos="0.75 0 0.001" size="1.2 0.7 0.001" rgba="0 0 1 0.05"/>
    <site name="goal_box" type="cylinder" pos="1.45 0 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <include file="../../mjcf/robots/gripper.xml"/>
    <body name="box" pos="0.3 0 0.03">
      <freejoint name="box_free"/>
      <geom name="box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.5 0.005 0.0001"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.3 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
