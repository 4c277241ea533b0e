<!-- Shared world settings for nudge scenes: physics options, the floor and its look.
     Include at the top of <mujoco>. Objects carry geom priority="1" so their own friction, not
     the floor's, decides the object-floor contact (MuJoCo takes the higher priority's values). -->
<mujocoinclude>
  <option timestep="0.002" integrator="implicitfast" cone="pyramidal"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.82 0.8" rgb2="0.74 0.74 0.72" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.05"/>
  </asset>
  <default>
    <default class="object">
      <geom contype="3" conaffinity="3" priority="1" condim="3" rgba="0.2 0.7 0.3 1"/>
    </default>
    <default class="wall">
      <geom type="box" contype="3" conaffinity="3" rgba="0.75 0.2 0.2 1"/>
    </default>
  </default>
</mujocoinclude>
