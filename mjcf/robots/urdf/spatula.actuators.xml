<!-- The velocity actuators of nudge robot 'spatula' (nudge scene convention: world-frame vx, vy and yaw rate),
     written by (flags without their dashes): nudge robot import mjcf/robots/urdf/spatula.urdf out mjcf/robots/urdf/spatula.xml
     ctrlrange is the velocity limit; forcerange bounds the push. Include after the scene's worldbody.
-->
<mujocoinclude>
  <actuator>
    <velocity name="robot_vx" joint="robot_x" kv="40" ctrlrange="-0.6 0.6" forcerange="-6 6"/>
    <velocity name="robot_vy" joint="robot_y" kv="40" ctrlrange="-0.6 0.6" forcerange="-6 6"/>
    <velocity name="robot_vyaw" joint="robot_yaw" kv="0.3" ctrlrange="-1.4 1.4" forcerange="-0.2 0.2"/>
  </actuator>
</mujocoinclude>
