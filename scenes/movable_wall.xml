<!-- movable_wall (the paper's Movable Wall): the goal lies inside a pocket of static walls
     (inner x 1.1..1.6, y 0.05..0.45: 0.4 m wide, gripper 0.17 m) that opens towards the start.
     A light long box, the movable wall (0.05 x 0.46 x 0.06 m), lies across the opening,
     7.5 cm in front of it. It is longer than the opening is wide, so pushing it straight ahead
     jams it against the pocket's side walls: it is a movable obstacle (not a target, no goal)
     that must be pushed aside (slid along y, or turned) before the box can go in.
       box:          0.1 x 0.1 x 0.06 m, 0.2 kg, floor friction 0.5; goal radius 0.1 at (1.35, 0.25)
       movable_wall: 0.05 x 0.46 x 0.06 m, 0.15 kg, floor friction 0.5 (no goal)
     The robot starts 5 mm behind the box. nudge scene v1 (README "Scene conventions"). -->
<mujoco model="movable_wall">
  <include file="../mjcf/table.xml"/>
  <worldbody>
    <light pos="0.55 0.25 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.6, 1.7], y in [-0.3, 0.8] -->
    <site name="workspace" type="box" pos="0.55 0.25 0.001" size="1.15 0.55 0.001" rgba="0 0 1 0.05"/>
    <!-- the pocket: side walls x 1.1..1.6 at y 0..0.05 and 0.45..0.5, back wall x 1.6..1.65 -->
    <geom name="pocket_bottom" class="wall" pos="1.35 0.025 0.05" size="0.25 0.025 0.05"/>
    <geom name="pocket_top" class="wall" pos="1.35 0.475 0.05" size="0.25 0.025 0.05"/>
    <geom name="pocket_back" class="wall" pos="1.625 0.25 0.05" size="0.025 0.25 0.05"/>
    <site name="goal_box" type="cylinder" pos="1.35 0.25 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <include file="../mjcf/robots/gripper.xml"/>
    <body name="box" pos="-0.3 0.25 0.03">
      <freejoint name="box_free"/>
      <geom name="box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.5 0.005 0.0001"/>
    </body>
    <!-- across the opening: x 0.975..1.025, y 0.02..0.48 -->
    <body name="movable_wall" pos="1.0 0.25 0.03">
      <freejoint name="movable_wall_free"/>
      <geom name="movable_wall_geom" class="object" type="box" size="0.025 0.23 0.03" mass="0.15" friction="0.5 0.005 0.0001" rgba="0.95 0.6 0.2 1"/>
    </body>
  </worldbody>
  <include file="../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="-0.375 0.25 0  -0.3 0.25 0.03 1 0 0 0  1.0 0.25 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
