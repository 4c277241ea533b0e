"""Test fixture: a small push data set in the `nudge datagen` format, from real MuJoCo physics.

This is NOT the training data generator (that is the Rust command `nudge datagen`). It exists so
that the pipeline's own tests run on physically meaningful data without the Rust side: a disk
pusher (slide x, slide y, hinge yaw, velocity actuators, no contact with the floor) and one
free-joint box on a plane, with the same settings as `mjcf/robots/disk.xml`,
`mjcf/robot_actuators.xml` and `mjcf/table.xml`.

Each sample: pick an object variant (box half-extents, mass, friction), put the object at the
world origin with a random yaw, put the robot at a random non-penetrating pose within 0.4 m of
the object, run the action (velocity given in the object's initial frame, turned into the world
frame for `ctrl`) for round(duration / timestep) steps, then zero control until the scene is at
rest.  The record holds everything in the object's initial frame, as the data contract says.
"""

from __future__ import annotations

import json
import os
import math
import time
from dataclasses import dataclass

import numpy as np

ROBOT_RADIUS = 0.05
TIMESTEP = 0.002
REST_LIN = 2e-3  # m/s, every linear qvel below this ...
REST_ANG = 2e-2  # rad/s ... and every angular one below this: at rest
T_MAX = 4.0  # s of settling before an action is declared invalid

WORLD_XML = """
<mujoco model="nudge_synthetic_disk">
  <option timestep="{dt}" integrator="implicitfast" cone="pyramidal"/>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1" contype="1" conaffinity="1"/>
    <body name="robot" pos="0 0 0.035">
      <joint name="robot_x" type="slide" axis="1 0 0" damping="0.5"/>
      <joint name="robot_y" type="slide" axis="0 1 0" damping="0.5"/>
      <joint name="robot_yaw" type="hinge" axis="0 0 1" damping="0.01"/>
      <geom name="robot_disk" type="cylinder" size="{rr} 0.025" mass="1.0"
            contype="2" conaffinity="2" friction="0.6 0.005 0.0001"/>
    </body>
    <body name="box" pos="0 0 {hz}">
      <freejoint name="box_free"/>
      <geom name="box_geom" type="box" size="{hx} {hy} {hz}" mass="{mass}"
            friction="{fr} 0.005 0.0001" contype="3" conaffinity="3" priority="1" condim="3"/>
    </body>
  </worldbody>
  <actuator>
    <velocity name="robot_vx" joint="robot_x" kv="40" ctrlrange="-0.6 0.6" forcerange="-6 6"/>
    <velocity name="robot_vy" joint="robot_y" kv="40" ctrlrange="-0.6 0.6" forcerange="-6 6"/>
    <velocity name="robot_vyaw" joint="robot_yaw" kv="0.3" ctrlrange="-1.4 1.4" forcerange="-0.2 0.2"/>
  </actuator>
</mujoco>
"""

NU_RANGES = {  # object property ranges of the fixture
    "half_x": (0.03, 0.07),
    "half_y": (0.03, 0.07),
    "mass_kg": (0.05, 0.5),
    "friction": (0.2, 0.8),
}


def world_xml(half_x: float, half_y: float, mass: float, friction: float, half_z: float = 0.03) -> str:
    return WORLD_XML.format(dt=TIMESTEP, rr=ROBOT_RADIUS, hx=half_x, hy=half_y, hz=half_z,
                            mass=mass, fr=friction)


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def box_clearance(px, py, hx, hy):
    """Distance from a point (object frame) to the box rectangle, 0 inside."""
    dx = np.maximum(np.abs(px) - hx, 0.0)
    dy = np.maximum(np.abs(py) - hy, 0.0)
    return np.hypot(dx, dy)


@dataclass
class Variant:
    nu: np.ndarray  # (4,) half_x, half_y, mass, friction
    model: object
    data: object


def make_variant(nu) -> Variant:
    import mujoco

    m = mujoco.MjModel.from_xml_string(world_xml(*[float(v) for v in nu]))
    return Variant(np.asarray(nu, float), m, mujoco.MjData(m))


def simulate(variant: Variant, obj_yaw: float, x_r, u):
    """Run one action. x_r = robot (x, y, yaw) in the object frame; u = (vx, vy, vyaw, T) with the
    velocity in the object frame. Returns (dx_o (3,) in the object's initial frame, valid)."""
    import mujoco

    m, d = variant.model, variant.data
    hz = 0.03
    c, s = math.cos(obj_yaw), math.sin(obj_yaw)
    mujoco.mj_resetData(m, d)
    # robot world pose: object at origin with yaw obj_yaw
    rx, ry, ryaw = x_r
    d.qpos[0] = c * rx - s * ry
    d.qpos[1] = s * rx + c * ry
    d.qpos[2] = obj_yaw + ryaw
    d.qpos[3:6] = (0.0, 0.0, hz)
    d.qpos[6:10] = (math.cos(obj_yaw / 2), 0.0, 0.0, math.sin(obj_yaw / 2))
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)
    vx, vy, vyaw, dur = u
    d.ctrl[:] = (c * vx - s * vy, s * vx + c * vy, vyaw)
    push_steps = max(1, int(round(dur / m.opt.timestep)))
    mujoco.mj_step(m, d, nstep=push_steps)
    d.ctrl[:] = 0.0
    settle_max = int(round(T_MAX / m.opt.timestep))
    done, rest = 0, False
    while done < settle_max:
        mujoco.mj_step(m, d, nstep=10)
        done += 10
        qv = d.qvel
        if (np.all(np.abs(qv[[0, 1, 3, 4, 5]]) < REST_LIN) and np.all(np.abs(qv[[2, 6, 7, 8]]) < REST_ANG)):
            rest = True
            break
    mujoco.mj_kinematics(m, d)
    q = d.qpos
    ok = rest and np.all(np.isfinite(q)) and not np.any(d.warning.number > 0)
    # object must stay flat on the floor
    w, qx, qy, qz = q[6:10]
    tilt = 2.0 * math.asin(min(1.0, math.sqrt(qx * qx + qy * qy)))
    ok = ok and tilt < 0.1 and abs(q[5] - hz) < 0.01
    yaw_w = math.atan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
    px, py = q[3], q[4]
    dx_o = np.array([c * px + s * py, -s * px + c * py, float(wrap(yaw_w - obj_yaw))])
    return dx_o, bool(ok)


def generate(n: int, seed: int = 0, n_variants: int = 8, toward_prob: float = 0.8):
    """Generate n samples; returns a dict in the data-contract layout (without meta)."""
    rng = np.random.default_rng(seed)
    lo = np.array([r[0] for r in NU_RANGES.values()])
    hi = np.array([r[1] for r in NU_RANGES.values()])
    variants = [make_variant(lo + (hi - lo) * rng.random(4)) for _ in range(n_variants)]
    x_r = np.zeros((n, 3))
    nu = np.zeros((n, 4))
    u = np.zeros((n, 4))
    dx_o = np.zeros((n, 3))
    valid = np.zeros(n, bool)
    for i in range(n):
        var = variants[i % n_variants]
        hx, hy = var.nu[0], var.nu[1]
        while True:  # robot position: uniform in the 0.4 m disc, not penetrating the box
            r = 0.4 * rng.random()  # uniform radius: denser near the object, more contacts
            a = rng.uniform(-math.pi, math.pi)
            px, py = r * math.cos(a), r * math.sin(a)
            if box_clearance(px, py, hx, hy) > ROBOT_RADIUS + 0.003:
                break
        ryaw = rng.uniform(-math.pi, math.pi)
        speed = rng.uniform(0.05, 0.6)
        if rng.random() < toward_prob:
            ang = math.atan2(-py, -px) + rng.normal(0.0, 0.3)
        else:
            ang = rng.uniform(-math.pi, math.pi)
        act = np.array([speed * math.cos(ang), speed * math.sin(ang),
                        rng.uniform(-1.4, 1.4), rng.uniform(0.05, 0.6)])
        obj_yaw = rng.uniform(-math.pi, math.pi)
        out, ok = simulate(var, obj_yaw, (px, py, ryaw), act)
        x_r[i] = (px, py, ryaw)
        nu[i] = var.nu
        u[i] = act
        dx_o[i] = out
        valid[i] = ok
    return {"x_r": x_r, "nu": nu, "u": u, "dx_o": dx_o, "valid": valid}


def write_npz(path: str, n: int = 3000, seed: int = 0, n_variants: int = 8) -> dict:
    """Generate and write a fixture data set to `path` (.npz); returns the meta dict."""
    import mujoco

    t0 = time.time()
    arrays = generate(n, seed=seed, n_variants=n_variants)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    xml_path = os.path.splitext(path)[0] + "_world.xml"
    with open(xml_path, "w") as f:
        f.write(world_xml(0.05, 0.05, 0.2, 0.4))
    meta = {
        "generator": "nudge_train.synthetic (test fixture)",
        "robot_name": "synthetic_disk",
        "robot_path": xml_path,
        "mujoco_version": mujoco.__version__,
        "seed": seed,
        "samples": n,
        "ranges": {"nu": NU_RANGES, "robot_radius_max": 0.4,
                   "u": {"vx": [-0.6, 0.6], "vy": [-0.6, 0.6], "vyaw": [-1.4, 1.4], "duration_s": [0.05, 0.6]}},
        "generation_time_s": round(time.time() - t0, 3),
    }
    np.savez(path, **arrays, meta=np.array(json.dumps(meta)))
    return meta


def physics_check(model_dir: str, n: int = 200, seed: int = 0, weights=(1.0, 1.0, 0.1),
                  max_translation: float | None = None):
    """Run the exported policy.onnx in this fixture's MuJoCo world and compare the real outcome with
    the naive baseline (full speed straight at the object's target position) and with doing nothing.
    The robot starts 0.1-0.25 m behind the object (opposite to the desired displacement).  Returns
    the mean weighted squared distance sum_j w_j (x'_j - x^d_j)^2 of each."""
    import onnxruntime as ort

    with open(os.path.join(model_dir, "model.json")) as f:
        model = json.load(f)
    gr = model["desired_displacement_range"]
    mt = max_translation or gr["max_translation_m"]
    sess = ort.InferenceSession(os.path.join(model_dir, "policy.onnx"), providers=["CPUExecutionProvider"])
    rng = np.random.default_rng(seed)
    lo = np.array([r[0] for r in NU_RANGES.values()])
    hi = np.array([r[1] for r in NU_RANGES.values()])
    w = np.asarray(weights)
    res = {"policy": [], "naive": [], "still": []}
    variants = [make_variant(lo + (hi - lo) * rng.random(4)) for _ in range(8)]
    for i in range(n):
        var = variants[i % len(variants)]
        a = rng.uniform(-math.pi, math.pi)
        r = mt * rng.uniform(0.3, 1.0)
        goal = np.array([r * math.cos(a), r * math.sin(a), rng.uniform(-1, 1) * gr["max_rotation_rad"]])
        back = rng.uniform(0.1, 0.25) + max(var.nu[0], var.nu[1])
        x_r = np.array([-back * math.cos(a), -back * math.sin(a), a])
        obs = np.concatenate([[x_r[0], x_r[1], math.cos(a), math.sin(a)], goal, var.nu]).astype(np.float32)
        u_pol = sess.run(None, {"obs": obs[None]})[0][0].astype(float)
        to = goal[:2] - x_r[:2]
        dist = float(np.hypot(*to))
        u_naive = np.array([0.6 * to[0] / dist, 0.6 * to[1] / dist, 0.0, float(np.clip(dist / 0.6, 0.05, 0.6))])
        obj_yaw = rng.uniform(-math.pi, math.pi)
        for name, u in (("policy", u_pol), ("naive", u_naive)):
            out, ok = simulate(var, obj_yaw, x_r, u)
            if ok:
                e = out - goal
                e[2] = float(wrap(e[2]))
                res[name].append(float(np.sum(w * e * e)))
        res["still"].append(float(np.sum(w * goal * goal)))
    return {k: {"mean": float(np.mean(v)), "n": len(v)} for k, v in res.items()}


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description="write a synthetic fixture data set (tests only)")
    ap.add_argument("--out", required=True)
    ap.add_argument("-n", type=int, default=3000)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    meta = write_npz(a.out, a.n, a.seed)
    print(json.dumps(meta, indent=1))
