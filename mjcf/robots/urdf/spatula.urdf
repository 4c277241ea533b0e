<?xml version="1.0"?>
<!-- spatula: nudge's URDF pusher (README, "Robots from URDF"). A chassis box with a flared blade
     in front (a convex mesh, meshes/spatula_blade.stl, written by scripts/make_spatula_blade.py),
     a rubber lip along the blade's front edge (a capsule lying along y), two corner bumpers
     (upright cylinders) and a beacon on top (a sphere), all joined by fixed joints, so nudge
     merges them into one rigid body. The links' inertials are those of uniform solids of
     their shapes (the blade's as a 0.04 x 0.14 x 0.03 m plate about its centroid). Frame: x
     points forward, out of the blade; the chassis' centre is the origin. 0.82 kg in all.
     MuJoCo reads this file natively too (tests/urdf.rs compiles it and compares with the import). -->
<robot name="spatula">
  <material name="chassis_blue"><color rgba="0.25 0.35 0.8 1"/></material>
  <material name="blade_steel"><color rgba="0.6 0.62 0.66 1"/></material>
  <material name="rubber"><color rgba="0.12 0.12 0.12 1"/></material>

  <link name="chassis">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="4.833333333333333e-4" ixy="0" ixz="0" iyy="2.1666666666666666e-4" iyz="0" izz="5.666666666666667e-4"/>
    </inertial>
    <visual><geometry><box size="0.06 0.1 0.04"/></geometry><material name="chassis_blue"/></visual>
    <collision><geometry><box size="0.06 0.1 0.04"/></geometry></collision>
  </link>

  <link name="blade">
    <inertial>
      <origin xyz="0.021904761904761906 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="3.4166666666666666e-4" ixy="0" ixz="0" iyy="4.1666666666666665e-5" iyz="0" izz="3.5333333333333335e-4"/>
    </inertial>
    <visual><geometry><mesh filename="meshes/spatula_blade.stl"/></geometry><material name="blade_steel"/></visual>
    <collision><geometry><mesh filename="meshes/spatula_blade.stl"/></geometry></collision>
  </link>
  <joint name="blade_mount" type="fixed">
    <parent link="chassis"/><child link="blade"/>
    <origin xyz="0.03 0 -0.005"/>
  </joint>

  <link name="lip">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1.0846666666666667e-4" ixy="0" ixz="0" iyy="1.0846666666666667e-4" iyz="0" izz="3.6e-6"/>
    </inertial>
    <visual><geometry><capsule radius="0.012" length="0.16"/></geometry><material name="rubber"/></visual>
    <collision><geometry><capsule radius="0.012" length="0.16"/></geometry></collision>
  </link>
  <joint name="lip_mount" type="fixed">
    <parent link="blade"/><child link="lip"/>
    <!-- roll a quarter turn: the capsule's axis (its z) lies along the robot's y -->
    <origin xyz="0.04 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>

  <link name="bumper_left">
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="3.1666666666666667e-6" ixy="0" ixz="0" iyy="3.1666666666666667e-6" iyz="0" izz="1e-6"/>
    </inertial>
    <visual><geometry><cylinder radius="0.01" length="0.04"/></geometry><material name="rubber"/></visual>
    <collision><geometry><cylinder radius="0.01" length="0.04"/></geometry></collision>
  </link>
  <joint name="bumper_left_mount" type="fixed">
    <parent link="chassis"/><child link="bumper_left"/>
    <origin xyz="-0.03 0.05 0"/>
  </joint>

  <link name="bumper_right">
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="3.1666666666666667e-6" ixy="0" ixz="0" iyy="3.1666666666666667e-6" iyz="0" izz="1e-6"/>
    </inertial>
    <visual><geometry><cylinder radius="0.01" length="0.04"/></geometry><material name="rubber"/></visual>
    <collision><geometry><cylinder radius="0.01" length="0.04"/></geometry></collision>
  </link>
  <joint name="bumper_right_mount" type="fixed">
    <parent link="chassis"/><child link="bumper_right"/>
    <origin xyz="-0.03 -0.05 0"/>
  </joint>

  <link name="beacon">
    <inertial>
      <mass value="0.03"/>
      <inertia ixx="4.8e-6" ixy="0" ixz="0" iyy="4.8e-6" iyz="0" izz="4.8e-6"/>
    </inertial>
    <visual><geometry><sphere radius="0.02"/></geometry><material name="chassis_blue"/></visual>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="beacon_mount" type="fixed">
    <parent link="chassis"/><child link="beacon"/>
    <origin xyz="0 0 0.02"/>
  </joint>
</robot>
