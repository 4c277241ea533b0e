<!-- The robot's velocity actuators (nudge scene convention): world-frame vx, vy and yaw rate.
     ctrlrange is the velocity limit (0.6 m/s, 0.6 m/s, 1.4 rad/s, as in the paper); forcerange
     bounds the acceleration (about 6 m/s^2 for a 1 kg robot). Include inside <mujoco>. -->
<mujocoinclude>
  <actuator>
    <velocity name="robot_vx" joint="robot_x" kv="40" ctrlrange="-0.6 0.6" forcerange="-6 6"/>
    <velocity name="robot_vy" joint="robot_y" kv="40" ctrlrange="-0.6 0.6" forcerange="-6 6"/>
    <velocity name="robot_vyaw" joint="robot_yaw" kv="0.3" ctrlrange="-1.4 1.4" forcerange="-0.2 0.2"/>
  </actuator>
</mujocoinclude>
