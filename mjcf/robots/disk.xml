<!-- nudge robot: a round pusher (a disk of radius 5 cm). Included inside <worldbody>.
     Collision bits as for the gripper: never touches the floor, touches objects and walls. -->
<mujocoinclude>
  <body name="robot" pos="0 0 0.035">
    <joint name="robot_x" type="slide" axis="1 0 0" damping="0.5"/>
    <joint name="robot_y" type="slide" axis="0 1 0" damping="0.5"/>
    <joint name="robot_yaw" type="hinge" axis="0 0 1" damping="0.01"/>
    <geom name="robot_disk" type="cylinder" size="0.05 0.025" mass="1.0"
          contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
  </body>
</mujocoinclude>
