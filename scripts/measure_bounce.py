#!/usr/bin/env python3
"""Measures how MuJoCo's soft contacts bounce: the paper scenes' normal box (0.1 kg, floor
friction 0.2) sliding at 0.5 m/s into a static wall 2 cm ahead, under a few contact settings
(`solref` on the box's geom). Restitution e = -(speed just after the impact) / (speed just
before). MuJoCo takes one geom's solref for a contact (the box's: it has the higher priority),
so the setting also applies to the box's floor contact; the second figure is the largest |qvel|
of the box left lying on the floor, 4-8 s after it was set down (nudge's rest threshold is
1e-3).

    .venv/bin/python scripts/measure_bounce.py

The authors' Box2D bodies have restitution 1.0; scenes/README.md ("The paper's scenarios")
says why the paper scenes keep MuJoCo's default contact all the same.
"""
import os

import mujoco

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def world(solref, box_x, wall):
    """The normal box at x = box_x on the floor, with a wall at x 0.475..0.525 if `wall`."""
    attr = f'solref="{solref}"' if solref else ""
    wall_geom = '<geom name="wall" class="wall" pos="0.5 0 0.05" size="0.025 0.5 0.05"/>' if wall else ""
    xml = f"""<mujoco>
  <include file="{ROOT}/mjcf/table.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1" contype="1" conaffinity="1"/>
    {wall_geom}
    <body name="box" pos="{box_x} 0 0.03">
      <freejoint/>
      <geom class="object" type="box" size="0.05 0.05 0.03" mass="0.1" friction="0.2 0.005 0.0001" {attr}/>
    </body>
  </worldbody>
</mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    return m, mujoco.MjData(m)


def bounce(solref):
    m, d = world(solref, 0.405, wall=True)
    d.qvel[0] = 0.5
    wall = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "wall")
    before = after = None
    for _ in range(1000):
        v = d.qvel[0]
        mujoco.mj_step(m, d)
        touching = any(wall in (d.contact[i].geom1, d.contact[i].geom2) for i in range(d.ncon))
        if touching and before is None:
            before = v
        if before is not None and not touching and d.qvel[0] < 0:
            after = d.qvel[0]
            break
    return before, after


def resting_jitter(solref):
    m, d = world(solref, 0.0, wall=False)
    worst = 0.0
    for step in range(4000):
        mujoco.mj_step(m, d)
        if step >= 2000:
            worst = max(worst, float(abs(d.qvel).max()))
    return worst


for label, solref in [("MuJoCo default (0.02, 1): the paper scenes", None), ("dampratio 0.5", "0.02 0.5"), ("dampratio 0.2", "0.02 0.2"), ("direct, stiffness 1e4, damping 0", "-10000 0")]:
    before, after = bounce(solref)
    e = -after / before if before and after is not None else 0.0
    print(f"{label:45s} e = {e:.2f} (before {before:.3f} m/s, after {after if after is not None else 0:.3f} m/s); lying on the floor, |qvel| up to {resting_jitter(solref):.1e}")
