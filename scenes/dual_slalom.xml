<!-- dual_slalom (the paper's Dual Slalom): the slalom walls with two targets of different
     physical properties, both starting on the left.
       slippery_box:   0.1 x 0.1 x 0.06 m box, 0.2 kg, floor friction 0.15 (slides on ~6 cm);
                       goal radius 0.15 at (1.4, 0.0)
       heavy_cylinder: radius 0.05, height 0.06 m, 0.6 kg, floor friction 0.6 (stops with the
                       robot); goal radius 0.1 at (1.4, 0.5)
     Gaps 0.35 m as in slalom.xml. The robot starts 5 mm behind the slippery box.
     nudge scene v1 (README "Scene conventions"). -->
<mujoco model="dual_slalom">
  <include file="../mjcf/table.xml"/>
  <worldbody>
    <light pos="0.55 0.25 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.6, 1.7], y in [-0.3, 0.8] -->
    <site name="workspace" type="box" pos="0.55 0.25 0.001" size="1.15 0.55 0.001" rgba="0 0 1 0.05"/>
    <geom name="wall_bottom" class="wall" pos="0.2 0.05 0.05" size="0.025 0.4 0.05"/>
    <geom name="wall_top" class="wall" pos="0.85 0.45 0.05" size="0.025 0.4 0.05"/>
    <site name="goal_slippery_box" type="cylinder" pos="1.4 0 0.001" size="0.15 0.001" rgba="0.3 0.75 0.95 0.3"/>
    <site name="goal_heavy_cylinder" type="cylinder" pos="1.4 0.5 0.001" size="0.1 0.001" rgba="0.45 0.35 0.25 0.3"/>
    <include file="../mjcf/robots/gripper.xml"/>
    <body name="slippery_box" pos="-0.4 0 0.03">
      <freejoint name="slippery_box_free"/>
      <geom name="slippery_box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.15 0.005 0.0001" rgba="0.3 0.75 0.95 1"/>
    </body>
    <body name="heavy_cylinder" pos="-0.4 0.5 0.03">
      <freejoint name="heavy_cylinder_free"/>
      <geom name="heavy_cylinder_geom" class="object" type="cylinder" size="0.05 0.03" mass="0.6" friction="0.6 0.005 0.0001" rgba="0.45 0.35 0.25 1"/>
    </body>
  </worldbody>
  <include file="../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="-0.475 0 0  -0.4 0 0.03 1 0 0 0  -0.4 0.5 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
