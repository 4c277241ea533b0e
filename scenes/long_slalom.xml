<!-- long_slalom (the paper's Long Slalom): slalom.xml stretched to four staggered walls,
     alternately standing on the bottom edge and hanging from the top edge, 0.65 m apart in x.
     Every gap is 0.35 m wide (gripper 0.17 m): above the bottom walls y 0.45..0.8, below the
     top walls y -0.3..0.05. Goal: the box's centre within 0.1 m of (2.6, 0).
     Box: 0.1 x 0.1 x 0.06 m, 0.2 kg, floor friction 0.5 (the normal box of slalom.xml).
     nudge scene v1 (README "Scene conventions"). -->
<mujoco model="long_slalom">
  <include file="../mjcf/table.xml"/>
  <worldbody>
    <light pos="1.15 0.25 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="4 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.6, 2.9], y in [-0.3, 0.8] -->
    <site name="workspace" type="box" pos="1.15 0.25 0.001" size="1.75 0.55 0.001" rgba="0 0 1 0.05"/>
    <geom name="wall_1_bottom" class="wall" pos="0.2 0.05 0.05" size="0.025 0.4 0.05"/>
    <geom name="wall_2_top" class="wall" pos="0.85 0.45 0.05" size="0.025 0.4 0.05"/>
    <geom name="wall_3_bottom" class="wall" pos="1.5 0.05 0.05" size="0.025 0.4 0.05"/>
    <geom name="wall_4_top" class="wall" pos="2.15 0.45 0.05" size="0.025 0.4 0.05"/>
    <site name="goal_box" type="cylinder" pos="2.6 0 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <include file="../mjcf/robots/gripper.xml"/>
    <body name="box" pos="-0.4 0 0.03">
      <freejoint name="box_free"/>
      <geom name="box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.5 0.005 0.0001"/>
    </body>
  </worldbody>
  <include file="../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="-0.475 0 0  -0.4 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
