<!-- clutter_08: one target box among 8 movable clutter boxes, pushed from (0.3, 0) into the
     goal disc at (1.45, 0). Written by scripts/make_clutter_scenes.py with seed 1 (edit
     the script, not this file); scenes/README.md, "The clutter family". nudge scene v1. -->
<mujoco model="clutter_08">
  <include file="../../mjcf/table.xml"/>
  <worldbody>
    <light pos="0.75 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [-0.45, 1.95], y in [-0.7, 0.7] -->
    <site name="workspace" type="box" pos="0.75 0 0.001" size="1.2 0.7 0.001" rgba="0 0 1 0.05"/>
    <site name="goal_box" type="cylinder" pos="1.45 0 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <include file="../../mjcf/robots/gripper.xml"/>
    <body name="box" pos="0.3 0 0.03">
      <freejoint name="box_free"/>
      <geom name="box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.5 0.005 0.0001"/>
    </body>
    <body name="clutter_01" pos="0.896805 -0.010102 0.03" quat="0.888723394 0 0 0.458443813">
      <freejoint name="clutter_01_free"/>
      <geom name="clutter_01_geom" class="object" type="box" size="0.038359 0.056186 0.03" mass="0.264566" friction="0.451014 0.005 0.0001" rgba="0.55 0.55 0.6 1"/>
    </body>
    <body name="clutter_02" pos="1.040959 0.288508 0.03" quat="0.006616313 0 0 -0.999978112">
      <freejoint name="clutter_02_free"/>
      <geom name="clutter_02_geom" class="object" type="box" size="0.054718 0.037346 0.03" mass="0.154252" friction="0.567153 0.005 0.0001" rgba="0.55 0.55 0.6 1"/>
    </body>
    <body name="clutter_03" pos="1.180999 -0.093882 0.03" quat="0.079855414 0 0 -0.996806457">
      <freejoint name="clutter_03_free"/>
      <geom name="clutter_03_geom" class="object" type="box" size="0.046135 0.053039 0.03" mass="0.184314" friction="0.589054 0.005 0.0001" rgba="0.55 0.55 0.6 1"/>
    </body>
    <body name="clutter_04" pos="1.027646 -0.518055 0.03" quat="0.641509882 0 0 -0.767114771">
      <freejoint name="clutter_04_free"/>
      <geom name="clutter_04_geom" class="object" type="box" size="0.048535 0.058479 0.03" mass="0.207181" friction="0.44332 0.005 0.0001" rgba="0.55 0.55 0.6 1"/>
    </body>
    <body name="clutter_05" pos="0.703147 -0.008079 0.03" quat="0.789734324 0 0 -0.613449017">
      <freejoint name="clutter_05_free"/>
      <geom name="clutter_05_geom" class="object" type="box" size="0.045947 0.047395 0.03" mass="0.184963" friction="0.446173 0.005 0.0001" rgba="0.55 0.55 0.6 1"/>
    </body>
    <body name="clutter_06" pos="0.732383 0.541798 0.03" quat="0.425931283 0 0 0.904755515">
      <freejoint name="clutter_06_free"/>
      <geom name="clutter_06_geom" class="object" type="box" size="0.035537 0.055939 0.03" mass="0.233468" friction="0.528459 0.005 0.0001" rgba="0.55 0.55 0.6 1"/>
    </body>
    <body name="clutter_07" pos="1.167735 0.069239 0.03" quat="0.99986223 0 0 0.01659885">
      <freejoint name="clutter_07_free"/>
      <geom name="clutter_07_geom" class="object" type="box" size="0.038022 0.043317 0.03" mass="0.258223" friction="0.542238 0.005 0.0001" rgba="0.55 0.55 0.6 1"/>
    </body>
    <body name="clutter_08" pos="1.378801 0.191934 0.03" quat="0.923522091 0 0 -0.383545235">
      <freejoint name="clutter_08_free"/>
      <geom name="clutter_08_geom" class="object" type="box" size="0.049725 0.035863 0.03" mass="0.186411" friction="0.559481 0.005 0.0001" rgba="0.55 0.55 0.6 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.3 0 0.03 1 0 0 0  0.896805 -0.010102 0.03 0.888723394 0 0 0.458443813  1.040959 0.288508 0.03 0.006616313 0 0 -0.999978112  1.180999 -0.093882 0.03 0.079855414 0 0 -0.996806457  1.027646 -0.518055 0.03 0.641509882 0 0 -0.767114771  0.703147 -0.008079 0.03 0.789734324 0 0 -0.613449017  0.732383 0.541798 0.03 0.425931283 0 0 0.904755515  1.167735 0.069239 0.03 0.99986223 0 0 0.01659885  1.378801 0.191934 0.03 0.923522091 0 0 -0.383545235"/>
  </keyframe>
</mujoco>
