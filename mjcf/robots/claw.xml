<!-- nudge robot: the paper authors' rigid-fingers claw (planner_tests, data/box2d/robots/
     rigid_fingers_robot.yaml): a 0.2 m palm bar with a wedge behind it and two angled fingers,
     0.32 m wide and 0.23 m deep; finger gap 0.12 m at the palm, 0.24 m mid-finger, 0.18 m at the
     tips; 0.8 kg, spread over its six convex pieces by area (to 0.01 g, the palm takes the rest).
     The authors' polygons, mapped into nudge's robot frame: their +y (the way the claw opens)
     is nudge's +x, their +x is nudge's -y, and the origin is the pieces' area centroid (their
     use_center_of_mass), (0.1000, 0.05073) in their frame. So a claw at the authors' yaw θ
     is a nudge robot at yaw θ + π/2. The palm's front face is at x = -0.0007 m, the finger tips
     at x = 0.129 m.
     Friction: the authors' robot-object contact friction is sqrt(0.1 · 1.5) = 0.39 (Box2D mixes
     the two bodies' values by their geometric mean); priority 2 makes MuJoCo take the claw's
     0.39 for every contact it has (objects carry priority 1).
     Include at the top level of a scene (not inside <worldbody>): it brings its mesh assets and
     its own <worldbody> section, which MuJoCo merges with the scene's.
     Collision bits: contype=2 conaffinity=2, so the claw never touches the floor. -->
<mujocoinclude>
  <asset>
    <mesh name="claw_palm" vertex="-0.05073 0.10000 -0.025 -0.05073 -0.10000 -0.025 -0.00073 -0.10000 -0.025 -0.00073 0.10000 -0.025 -0.05073 0.10000 0.025 -0.05073 -0.10000 0.025 -0.00073 -0.10000 0.025 -0.00073 0.10000 0.025"/>
    <mesh name="claw_back" vertex="-0.05073 0.10000 -0.025 -0.10073 0.00000 -0.025 -0.05073 -0.10000 -0.025 -0.05073 0.10000 0.025 -0.10073 0.00000 0.025 -0.05073 -0.10000 0.025"/>
    <mesh name="claw_finger_left_base" vertex="-0.00073 0.10000 -0.025 -0.00073 0.06000 -0.025 0.05927 0.12000 -0.025 0.05927 0.16000 -0.025 -0.00073 0.10000 0.025 -0.00073 0.06000 0.025 0.05927 0.12000 0.025 0.05927 0.16000 0.025"/>
    <mesh name="claw_finger_left_tip" vertex="0.05927 0.16000 -0.025 0.05927 0.12000 -0.025 0.12927 0.09000 -0.025 0.12927 0.12000 -0.025 0.05927 0.16000 0.025 0.05927 0.12000 0.025 0.12927 0.09000 0.025 0.12927 0.12000 0.025"/>
    <mesh name="claw_finger_right_base" vertex="-0.00073 -0.06000 -0.025 -0.00073 -0.10000 -0.025 0.05927 -0.16000 -0.025 0.05927 -0.12000 -0.025 -0.00073 -0.06000 0.025 -0.00073 -0.10000 0.025 0.05927 -0.16000 0.025 0.05927 -0.12000 0.025"/>
    <mesh name="claw_finger_right_tip" vertex="0.05927 -0.12000 -0.025 0.05927 -0.16000 -0.025 0.12927 -0.12000 -0.025 0.12927 -0.09000 -0.025 0.05927 -0.12000 0.025 0.05927 -0.16000 0.025 0.12927 -0.12000 0.025 0.12927 -0.09000 0.025"/>
  </asset>
  <worldbody>
    <body name="robot" pos="0 0 0.035">
      <joint name="robot_x" type="slide" axis="1 0 0" damping="0.5"/>
      <joint name="robot_y" type="slide" axis="0 1 0" damping="0.5"/>
      <joint name="robot_yaw" type="hinge" axis="0 0 1" damping="0.01"/>
      <geom name="robot_palm" type="mesh" mesh="claw_palm" mass="0.32390"
            contype="2" conaffinity="2" priority="2" friction="0.39 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
      <geom name="robot_back" type="mesh" mesh="claw_back" mass="0.16194"
            contype="2" conaffinity="2" priority="2" friction="0.39 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
      <geom name="robot_finger_left_base" type="mesh" mesh="claw_finger_left_base" mass="0.07773"
            contype="2" conaffinity="2" priority="2" friction="0.39 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
      <geom name="robot_finger_left_tip" type="mesh" mesh="claw_finger_left_tip" mass="0.07935"
            contype="2" conaffinity="2" priority="2" friction="0.39 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
      <geom name="robot_finger_right_base" type="mesh" mesh="claw_finger_right_base" mass="0.07773"
            contype="2" conaffinity="2" priority="2" friction="0.39 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
      <geom name="robot_finger_right_tip" type="mesh" mesh="claw_finger_right_tip" mass="0.07935"
            contype="2" conaffinity="2" priority="2" friction="0.39 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
    </body>
  </worldbody>
</mujocoinclude>
