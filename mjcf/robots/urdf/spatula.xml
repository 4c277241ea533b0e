<!-- nudge robot 'spatula', imported from URDF by nudge robot import (src/robot/); edit the URDF and import again
     (flags without their two dashes, which an XML comment cannot hold):
       nudge robot import mjcf/robots/urdf/spatula.urdf out mjcf/robots/urdf/spatula.xml
     source: mjcf/robots/urdf/spatula.urdf (sha256 1b3229bc3ecbb2dc9edf5cae166f1d77c564de34fd572d78c8500a437293acbf)
     settings:
       velocity limits 0.6 0.6 1.4 (vx m/s, vy m/s, vyaw rad/s: the actuators' ctrlrange) (default)
       actuator kv 40 40 0.3 (default), forcerange +-6 6 0.2 (default)
       joint damping 0.5 0.5 0.01 (default)
       friction 0.6 0.005 0.0001 (sliding, torsional, rolling) (default)
       contact bits: contype = conaffinity = 2 (default) (the floor's bit 1 never, objects' and walls' bit 2)
       height 0.03 m (default: the lowest collision point 0.01 m above the floor)
     collision geometry spans z 0.009999999999999998 to 0.07 m above the floor (nudge's objects are 0.06 m high)
     include at the TOP LEVEL of a scene, not inside the worldbody: it brings its mesh assets and its own
     worldbody section, which MuJoCo merges with the scene's; the actuators file goes after the worldbody.
     body 'robot' = base link 'chassis' + fixed links 'blade' (joint 'blade_mount'), 'lip' (joint 'lip_mount'), 'bumper_left' (joint 'bumper_left_mount'), 'bumper_right' (joint 'bumper_right_mount'), 'beacon' (joint 'beacon_mount')
     mass 0.8200000000000001 kg, centre of mass 0.015464576074332173 0 -0.0007926829268292683 (robot frame); the links' inertials (robot frame, about their centres of mass):
       chassis: mass 0.5 kg at 0 0 0, fullinertia 0.0004833333333333333 0.00021666666666666666 0.0005666666666666667 0 0 0
       blade: mass 0.2 kg at 0.051904761904761905 0 -0.005, fullinertia 0.00034166666666666666 4.1666666666666665e-5 0.0003533333333333334 0 0 0
       lip: mass 0.05 kg at 0.07 0 -0.005, fullinertia 0.00010846666666666667 3.6e-6 0.00010846666666666667 0 0 2.328507756980495e-20
       bumper_left: mass 0.02 kg at -0.03 0.05 0, fullinertia 3.1666666666666667e-6 3.1666666666666667e-6 1e-6 0 0 0
       bumper_right: mass 0.02 kg at -0.03 -0.05 0, fullinertia 3.1666666666666667e-6 3.1666666666666667e-6 1e-6 0 0 0
       beacon: mass 0.03 kg at 0 0 0.02, fullinertia 4.8e-6 4.8e-6 4.8e-6 0 0 0
     collision geoms:
       robot_chassis (box, from link 'chassis' collision 1)
       robot_blade (mesh, from link 'blade' collision 1, 8 vertices of mjcf/robots/urdf/meshes/spatula_blade.stl)
       robot_lip (capsule, from link 'lip' collision 1)
       robot_bumper_left (cylinder, from link 'bumper_left' collision 1)
       robot_bumper_right (cylinder, from link 'bumper_right' collision 1)
       robot_beacon (sphere, from link 'beacon' collision 1)
     note: capsule length read as MuJoCo's URDF loader reads it: the length of the cylinder part, between the two sphere centres
     note: 6 <visual> element(s) not imported (collision geometry is drawn instead, in the link's visual colour)
-->
<mujocoinclude>
  <asset>
    <mesh name="robot_blade_mesh" vertex="0 -0.05000000074505806 -0.014999999664723873 0.03999999910593033 0.09000000357627869 -0.014999999664723873 0.03999999910593033 -0.09000000357627869 -0.014999999664723873 0 0.05000000074505806 -0.014999999664723873 0 -0.05000000074505806 0.014999999664723873 0.03999999910593033 -0.09000000357627869 0.014999999664723873 0.03999999910593033 0.09000000357627869 0.014999999664723873 0 0.05000000074505806 0.014999999664723873"/>
  </asset>
  <worldbody>
    <body name="robot" pos="0 0 0.03">
      <joint name="robot_x" type="slide" axis="1 0 0" damping="0.5"/>
      <joint name="robot_y" type="slide" axis="0 1 0" damping="0.5"/>
      <joint name="robot_yaw" type="hinge" axis="0 0 1" damping="0.01"/>
      <inertial pos="0.015464576074332173 0 -0.0007926829268292683" mass="0.8200000000000001" fullinertia="0.0010623347560975611 0.0009145167316520106 0.0017589819755544495 0 5.9352787456445994e-5 2.329340604949326e-20"/>
      <geom name="robot_chassis" type="box" size="0.03 0.05 0.02" contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
      <geom name="robot_blade" type="mesh" mesh="robot_blade_mesh" pos="0.03 0 -0.005" contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.6 0.62 0.66 1"/>
      <geom name="robot_lip" type="capsule" size="0.012 0.08" pos="0.07 0 -0.005" quat="0.7071067811865476 0.7071067811865475 0 0" contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.12 0.12 0.12 1"/>
      <geom name="robot_bumper_left" type="cylinder" size="0.01 0.02" pos="-0.03 0.05 0" contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.12 0.12 0.12 1"/>
      <geom name="robot_bumper_right" type="cylinder" size="0.01 0.02" pos="-0.03 -0.05 0" contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.12 0.12 0.12 1"/>
      <geom name="robot_beacon" type="sphere" size="0.02" pos="0 0 0.02" contype="2" conaffinity="2" friction="0.6 0.005 0.0001" rgba="0.25 0.35 0.8 1"/>
    </body>
  </worldbody>
</mujocoinclude>
