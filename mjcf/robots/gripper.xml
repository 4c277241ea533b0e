<!-- nudge robot: a gripper-like pusher (a palm with two fingers, as in the paper's Fig. 1).
     Included inside <worldbody> of a scene. Frame: +x points from the palm along the fingers.
     Collision bits: robot geoms contype=2 conaffinity=2, so they never touch the floor
     (contype=1 conaffinity=1) but do touch objects and walls (contype=3 conaffinity=3). -->
<mujocoinclude>
  <body name="robot" pos="0 0 0.035">
    <joint name="robot_x" type="slide" axis="1 0 0" damping="0.5"/>
    <joint name="robot_y" type="slide" axis="0 1 0" damping="0.5"/>
    <joint name="robot_yaw" type="hinge" axis="0 0 1" damping="0.01"/>
    <geom name="robot_palm" type="box" size="0.02 0.085 0.025" pos="0 0 0" mass="0.6"
          contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
    <geom name="robot_finger_left" type="box" size="0.05 0.012 0.025" pos="0.07 0.073 0" mass="0.2"
          contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
    <geom name="robot_finger_right" type="box" size="0.05 0.012 0.025" pos="0.07 -0.073 0" mass="0.2"
          contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
  </body>
</mujocoinclude>
