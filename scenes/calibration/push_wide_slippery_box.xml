<!-- Friction calibration for the object "wide_slippery_box": an exact copy of the one in
     abc (wide_box_c), alone on the table. The robot starts with its
     palm 5 mm behind it. Push it straight ahead, then compare where it comes to rest with
     where the robot stopped (scenes/README.md, "Friction calibration"):
       nudge simulate scenes/calibration/push_wide_slippery_box.xml --action 0.5,0,0,0.6 --out /tmp/p.json
     Not a planning problem (no goal) and not one of the scenarios.
     nudge scene v1 (README "Scene conventions"). -->
<mujoco model="push_wide_slippery_box">
  <include file="../../mjcf/table.xml"/>
  <worldbody>
    <light pos="0.5 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <site name="workspace" type="box" pos="0.5 0 0.001" size="1.0 0.6 0.001" rgba="0 0 1 0.05"/>
    <include file="../../mjcf/robots/gripper.xml"/>
    <body name="wide_slippery_box" pos="0.125 0 0.03">
      <freejoint name="wide_slippery_box_free"/>
      <geom name="wide_slippery_box_geom" class="object" type="box" size="0.1 0.05 0.03" mass="0.3" friction="0.15 0.005 0.0001" rgba="0.3 0.75 0.95 1"/>
    </body>
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.125 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
