"""MuJoCo's own reading of a URDF and of its nudge import, as JSON (tests/urdf.rs compares).

    .venv/bin/python tests/urdf_compare.py ROBOT.urdf BASE_LINK IMPORTED.xml IMPORTED.actuators.xml

Everything is expressed in the robot frame: the base link's frame for the URDF, body `robot`'s
frame for the import.
- links: MuJoCo's URDF loader with fusestatic off (one body per link): each link's mass, centre
  of mass and full inertia about it (ximat diag(inertia) ximat^T, so the principal axes MuJoCo
  picked do not matter);
- fused: MuJoCo's own merge of the fixed links (fusestatic on, a free joint on the base so that
  it is not fused into the world);
- imported: body `robot` of the import compiled in a test world (floor, workspace, robot);
- geoms of both: type, size, pose, and for meshes the vertices in the robot frame (MuJoCo moves
  a mesh's vertices into its inertial frame and the geom pose with them; the vertices in the
  robot frame are what it collides with).
"""
import json
import sys
import tempfile
import os

import mujoco
import numpy as np


def frame(m, d, b):
    return d.xpos[b].copy(), d.xmat[b].reshape(3, 3).copy()


def inertial(m, d, b, base):
    p, r = frame(m, d, base)
    com = r.T @ (d.xipos[b] - p)
    ri = r.T @ d.ximat[b].reshape(3, 3)
    full = ri @ np.diag(m.body_inertia[b]) @ ri.T
    return {"mass": float(m.body_mass[b]), "com": com.tolist(), "inertia": full.reshape(9).tolist()}


def geoms(m, d, base, bodies):
    p, r = frame(m, d, base)
    out = []
    for g in range(m.ngeom):
        if m.geom_bodyid[g] not in bodies:
            continue
        gr = r.T @ d.geom_xmat[g].reshape(3, 3)
        gp = r.T @ (d.geom_xpos[g] - p)
        e = {"type": int(m.geom_type[g]), "size": m.geom_size[g].tolist(), "pos": gp.tolist(), "mat": gr.reshape(9).tolist()}
        if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH:
            k = m.geom_dataid[g]
            a, n = m.mesh_vertadr[k], m.mesh_vertnum[k]
            v = m.mesh_vert[a:a + n].astype(np.float64)
            e["vertices"] = (v @ gr.T + gp).tolist()
        out.append(e)
    return out


def main():
    urdf, base_name, robot_xml, actuators_xml = sys.argv[1:5]
    spec = mujoco.MjSpec.from_file(urdf)
    spec.compiler.fusestatic = False
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, base_name)
    links = {m.body(b).name: inertial(m, d, b, base) for b in range(1, m.nbody)}
    urdf_geoms = geoms(m, d, base, set(range(1, m.nbody)))

    spec = mujoco.MjSpec.from_file(urdf)
    spec.compiler.fusestatic = True
    b = spec.body(base_name)
    if not any(j.type == mujoco.mjtJoint.mjJNT_FREE for j in b.joints):
        b.add_freejoint()
    mf = spec.compile()
    df = mujoco.MjData(mf)
    mujoco.mj_kinematics(mf, df)
    fb = mujoco.mj_name2id(mf, mujoco.mjtObj.mjOBJ_BODY, base_name)
    fused = inertial(mf, df, fb, fb)
    fused["bodies"] = int(mf.nbody)

    top = "<worldbody" in open(robot_xml).read().split("-->", 1)[-1]
    inc = f'<include file="{os.path.abspath(robot_xml)}"/>'
    world = f"""<mujoco>{inc if top else ''}<worldbody>
      <geom name="floor" type="plane" size="5 5 0.1" contype="1" conaffinity="1"/>
      {'' if top else inc}</worldbody><include file="{os.path.abspath(actuators_xml)}"/></mujoco>"""
    with tempfile.TemporaryDirectory() as t:
        path = os.path.join(t, "world.xml")
        open(path, "w").write(world)
        mi = mujoco.MjModel.from_xml_path(path)
    di = mujoco.MjData(mi)
    mujoco.mj_kinematics(mi, di)
    rb = mujoco.mj_name2id(mi, mujoco.mjtObj.mjOBJ_BODY, "robot")
    imported = inertial(mi, di, rb, rb)
    imported["subtree_mass"] = float(mi.body_subtreemass[rb])
    json.dump({"links": links, "fused": fused, "urdf_geoms": urdf_geoms, "imported": imported, "imported_geoms": geoms(mi, di, rb, {rb})}, sys.stdout)


main()
