<!-- push_urdf: push_one with the spatula, the robot imported from URDF
     (mjcf/robots/urdf/spatula.urdf -> spatula.xml by `nudge robot import`; README, "Robots from
     URDF"): one box on an open table, pushed into the goal disc 0.6 m ahead.
     The spatula brings a mesh asset (its blade), so it is included at the top level, where it
     adds its own worldbody section; its actuators file goes after the worldbody.
     nudge scene v1 (see README "Scene conventions"). -->
<mujoco model="push_urdf">
  <include file="../mjcf/table.xml"/>
  <include file="../mjcf/robots/urdf/spatula.xml"/>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="grid" contype="1" conaffinity="1"/>
    <site name="workspace" type="box" pos="0.5 0 0.001" size="1.0 0.6 0.001" rgba="0 0 1 0.05"/>
    <site name="goal_box" type="cylinder" pos="1.0 0 0.001" size="0.1 0.001" rgba="0 0.8 0 0.3"/>
    <body name="box" pos="0.4 0 0.03">
      <freejoint name="box_free"/>
      <geom name="box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.4 0.005 0.0001"/>
    </body>
  </worldbody>
  <include file="../mjcf/robots/urdf/spatula.actuators.xml"/>
  <keyframe>
    <key name="start" qpos="0 0 0  0.4 0 0.03 1 0 0 0"/>
  </keyframe>
</mujoco>
