#!/usr/bin/env python3
"""Writes scenes/paper/*.xml: the paper authors' six test scenarios (and both Movable Wall
candidates) transcribed from their public files, JoshuaHaustein/planner_tests at commit b442c44,
data/box2d/ (planning_problems/, worlds/, objects/, robots/).

    python3 scripts/make_paper_scenes.py        # rewrites scenes/paper/*.xml

How the authors' numbers become MJCF (scenes/README.md, "The paper's scenarios"):
- a static body's pose is its polygon's origin (a corner of a wall), a movable body's pose is
  its polygon's area centroid (Box2D re-bases dynamic bodies to their centre of mass);
- every polygon becomes a prism 0.06 m high (walls 0.1 m): a box when it is an axis-aligned
  rectangle, else a convex mesh;
- ground ("translational") friction is a Box2D friction joint whose force is capped at
  mu * m * g: the same Coulomb law as MuJoCo's floor contact, so mu is taken as it is;
- the robot is mjcf/robots/claw.xml (rigid_fingers_robot.yaml); a claw at the authors' yaw
  theta is a nudge robot at theta + pi/2;
- static_collisions_allowed: false becomes nudge_object_obstacle_contact 0;
- the planner settings the authors' problem files give (biases 0.1, random-action probability
  0.001, naive shortcutting) become the scene's nudge_params, with the longest action held
  0.9 s: as far as the authors' longest ramped action reaches (0.54 m).
"""
import math
import os

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OUT = os.path.join(ROOT, "scenes", "paper")

BOX = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]]  # objects/box.yaml, box_light_slippery.yaml
WALL = [[0.0, 0.0], [0.4, 0.0], [0.4, 0.05], [0.0, 0.05]]  # objects/wall.yaml


def pts(flat):
    return [[flat[i], flat[i + 1]] for i in range(0, len(flat), 2)]


A_LETTER = [pts([0.00, 0.00, 0.04, 0.10, 0.05, 0.10, 0.05, 0.08, 0.02, 0.00]),
            pts([0.10, 0.00, 0.06, 0.10, 0.05, 0.10, 0.05, 0.08, 0.08, 0.0]),
            pts([0.03, 0.04, 0.04, 0.05, 0.06, 0.05, 0.07, 0.04])]
B_LETTER = [pts([0.00, 0.00, 0.00, 0.10, 0.02, 0.10, 0.02, 0.00]),
            pts([0.02, 0.00, 0.04, 0.01, 0.05, 0.025, 0.04, 0.025, 0.02, 0.015]),
            pts([0.02, 0.05, 0.04, 0.06, 0.05, 0.075, 0.04, 0.075, 0.02, 0.065]),
            pts([0.02, 0.05, 0.04, 0.04, 0.05, 0.025, 0.04, 0.025, 0.02, 0.035]),
            pts([0.02, 0.10, 0.04, 0.09, 0.05, 0.075, 0.04, 0.075, 0.02, 0.085])]
C_LETTER = [pts([0.00, 0.03, 0.00, 0.07, 0.02, 0.07, 0.02, 0.03]),
            pts([0.00, 0.03, 0.02, 0.03, 0.03, 0.015, 0.03, 0.00, 0.02, 0.00]),
            pts([0.06, 0.03, 0.04, 0.03, 0.03, 0.015, 0.03, 0.00, 0.04, 0.00]),
            pts([0.00, 0.07, 0.02, 0.07, 0.03, 0.085, 0.03, 0.10, 0.02, 0.10]),
            pts([0.06, 0.07, 0.04, 0.07, 0.03, 0.085, 0.03, 0.10, 0.04, 0.10])]

# (file, polygons, mass kg, ground friction) from objects/*.yaml
NORMAL_BOX = ("box.yaml", [BOX], 0.1, 0.2)
SLIPPERY_BOX = ("box_light_slippery.yaml", [BOX], 0.01, 0.05)
WALL_OBJECT = ("wall.yaml", [WALL], 0.1, 0.4)
A = ("aletter.yaml", A_LETTER, 0.05, 0.1)
B = ("bletter.yaml", B_LETTER, 0.1, 0.3)
C = ("cletter.yaml", C_LETTER, 0.2, 0.1)

SLALOM_WALLS = [("wall_1", (0.7, 0.3, 1.57)), ("wall_2", (1.2, -0.2, 1.57))]

# name -> everything the authors' problem and world files say
SCENARIOS = {
    "slalom": dict(
        paper="Slalom", problem="slalom.yaml", world="free_world_1m_2s.yaml",
        x=(-0.6, 1.7), y=(-0.3, 0.8), robot=(0.0, 0.0, 0.0), walls=SLALOM_WALLS,
        objects=[("box", NORMAL_BOX, (0.3, 0.2, -1.0))],
        goals=[("box", (1.4, 0.0), 0.1)], object_obstacle_contact=0),
    "slalom_slippery": dict(
        paper="Slalom Slippery", problem="slalom_slippery.yaml", world="free_world_1m_2s_slippery.yaml",
        x=(-0.6, 1.7), y=(-0.3, 0.8), robot=(0.0, 0.0, 0.0), walls=SLALOM_WALLS,
        objects=[("box", SLIPPERY_BOX, (0.3, 0.2, -1.0))],
        goals=[("box", (1.4, 0.0), 0.1)], object_obstacle_contact=0),
    "long_slalom": dict(
        paper="Long Slalom", problem="long_slalom.yaml", world="slalom_world_1m_4s.yaml",
        x=(-1.0, 2.2), y=(-0.3, 0.7), robot=(-0.7, 0.0, 0.0),
        walls=[("wall_1", (0.3, 0.3, 1.57)), ("wall_2", (0.8, -0.2, 1.57)), ("wall_3", (1.2, 0.3, 1.57)), ("wall_4", (1.7, -0.2, 1.57))],
        objects=[("box", NORMAL_BOX, (-0.3, 0.2, -1.0))],
        goals=[("box", (1.9, 0.0), 0.1)], object_obstacle_contact=0),
    "dual_slalom": dict(
        paper="Dual Slalom", problem="double_slalom.yaml", world="free_world_2m_2s.yaml",
        x=(-0.6, 1.7), y=(-0.3, 0.8), robot=(0.0, 0.0, 0.0), walls=SLALOM_WALLS,
        objects=[("box1", NORMAL_BOX, (0.3, 0.2, -1.0)), ("box2", SLIPPERY_BOX, (0.3, 0.6, -1.0))],
        goals=[("box1", (1.4, 0.0), 0.1), ("box2", (1.4, 0.6), 0.1)], object_obstacle_contact=0),
    "abc": dict(
        paper="ABC", problem="kth.yaml", world="kth_world.yaml",
        x=(-0.2, 2.0), y=(-0.2, 0.8), robot=(0.0, 0.0, 0.0), walls=[],
        objects=[("box_1", C, (0.5, 0.45, 0.0)), ("box_2", A, (1.0, 0.45, 0.0)), ("box_3", B, (1.5, 0.45, 0.0))],
        goals=[("box_1", (1.5, 0.3), 0.15), ("box_2", (0.5, 0.3), 0.15), ("box_3", (1.0, 0.3), 0.15)], object_obstacle_contact=0),
    "obstacle_wall": dict(
        paper="Movable Wall (probably)", problem="obstacle_wall.yaml", world="free_world_6m_0s.yaml",
        x=(-0.2, 2.0), y=(-0.2, 0.8), robot=(0.0, 0.0, 0.0), walls=[],
        objects=[("box_1", NORMAL_BOX, (0.77, 0.27, -1.0)), ("box_2", NORMAL_BOX, (1.74, 0.37, 0.0)), ("box_3", NORMAL_BOX, (1.9, 0.37, 0.0)),
                 ("box_4", NORMAL_BOX, (1.72, 0.194, 0.0)), ("box_5", NORMAL_BOX, (1.72, 0.02, 0.0)), ("box_6", NORMAL_BOX, (1.89, 0.02, 0.0))],
        goals=[("box_1", (1.9, 0.2), 0.1), ("box_2", (0.9, 0.1), 0.15)], object_obstacle_contact=1),
    "door": dict(
        paper="Movable Wall (possibly)", problem="door.yaml", world="door_world_2m_3s_hand.yaml",
        x=(-1.0, 2.0), y=(-0.3, 0.8), robot=(-0.7, 0.0, 0.0),
        walls=[("wall_1", (1.37, 0.40, 0.0)), ("wall_2", (1.82, 0.03, 1.57)), ("wall_3", (1.37, 0.04, 0.0))],
        objects=[("box", NORMAL_BOX, (-0.3, 0.2, -1.0)), ("movable_wall", WALL_OBJECT, (1.34, 0.2, 1.57))],
        goals=[("box", (1.6, 0.25), 0.1)], object_obstacle_contact=1),
}

# The authors' problem files set the three biases to 0.1 (nudge's defaults) and no
# action_noise, whose default in their planner is 0.001; they shortcut naively. Their action's
# duration (at most 0.6 s) is the plateau of a ramped velocity (RampVelocityControl: ramps of
# v / a each side, 0.3 s at 0.6 m/s and 2 m/s^2), so one action reaches 0.6 * (0.6 + 0.3) =
# 0.54 m; nudge holds its velocity (guide part 2), and reaches as far in 0.9 s.
# After a goal sample the authors' code moves a target drawn uniformly (sampleTargetObjectIndex);
# nudge draws it from the targets not yet in their goal (goal_sample_target=unsolved, the same
# on one-target scenes), which needed fewer iterations on abc and obstacle_wall (BENCHMARKS §8.6).
PARAMS = "p_rand=0.001 max_duration=0.9 shortcutters=naive goal_sample_target=unsolved"
OBJECT_HALF_HEIGHT = 0.03
WALL_HALF_HEIGHT = 0.05
COLOURS = ["0.2 0.7 0.3 1", "0.9 0.6 0.1 1", "0.6 0.3 0.8 1", "0.1 0.6 0.8 1", "0.8 0.8 0.2 1", "0.5 0.5 0.5 1"]


def area_centroid(poly):
    a = cx = cy = 0.0
    for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1]):
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    return abs(a) / 2.0, cx / (3.0 * a), cy / (3.0 * a)


def body_centroid(polys):
    """Box2D's centre of mass: fixtures of one density, overlaps counted twice (as Box2D does)."""
    parts = [area_centroid(p) for p in polys]
    total = sum(a for a, _, _ in parts)
    return total, sum(a * x for a, x, _ in parts) / total, sum(a * y for a, _, y in parts) / total


def is_axis_rectangle(poly):
    xs = sorted({round(x, 9) for x, _ in poly})
    ys = sorted({round(y, 9) for _, y in poly})
    return len(poly) == 4 and len(xs) == 2 and len(ys) == 2


def num(x):
    s = f"{x:.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def quat_z(yaw):
    return f"{num(math.cos(yaw / 2))} 0 0 {num(math.sin(yaw / 2))}"


def scene_xml(name, s):
    assets, bodies, goals, keyq = [], [], [], []
    rx, ry, ryaw = s["robot"]
    keyq.append(f"{num(rx)} {num(ry)} {num(ryaw + math.pi / 2)}")
    walls = []
    for wname, (wx, wy, wyaw) in s["walls"]:
        # static: the pose is the polygon's corner; the box's centre is R(yaw) (0.2, 0.025) from it
        c, sn = math.cos(wyaw), math.sin(wyaw)
        cx, cy = wx + c * 0.2 - sn * 0.025, wy + sn * 0.2 + c * 0.025
        walls.append(f'    <geom name="{wname}" class="wall" pos="{num(cx)} {num(cy)} {num(WALL_HALF_HEIGHT)}" quat="{quat_z(wyaw)}" size="0.2 0.025 {num(WALL_HALF_HEIGHT)}"/>')
    for k, (oname, (ofile, polys, mass, mu), (ox, oy, oyaw)) in enumerate(s["objects"]):
        total, gx, gy = body_centroid(polys)
        colour = COLOURS[k % len(COLOURS)]
        geoms = []
        given = 0.0
        for i, poly in enumerate(polys):
            a, _, _ = area_centroid(poly)
            # by area; the last piece takes what rounding left, so the pieces add up exactly
            m = round(mass * a / total, 6) if i + 1 < len(polys) else round(mass - given, 9)
            given += m
            local = [(x - gx, y - gy) for x, y in poly]
            if is_axis_rectangle(poly):
                xs = [x for x, _ in local]
                ys = [y for _, y in local]
                geoms.append(f'      <geom name="{oname}_{i}" class="object" type="box" pos="{num((min(xs) + max(xs)) / 2)} {num((min(ys) + max(ys)) / 2)} 0" size="{num((max(xs) - min(xs)) / 2)} {num((max(ys) - min(ys)) / 2)} {num(OBJECT_HALF_HEIGHT)}" mass="{m:.9g}" friction="{num(mu)} 0.005 0.0001" rgba="{colour}"/>')
            else:
                vertex = " ".join(f"{num(x)} {num(y)} {num(z)}" for z in (-OBJECT_HALF_HEIGHT, OBJECT_HALF_HEIGHT) for x, y in local)
                assets.append(f'    <mesh name="{oname}_{i}" vertex="{vertex}"/>')
                geoms.append(f'      <geom name="{oname}_{i}" class="object" type="mesh" mesh="{oname}_{i}" mass="{m:.9g}" friction="{num(mu)} 0.005 0.0001" rgba="{colour}"/>')
        bodies.append(f'    <!-- {oname}: objects/{ofile}, {num(mass)} kg, ground friction {num(mu)}; frame at its area centroid -->\n'
                      f'    <body name="{oname}" pos="{num(ox)} {num(oy)} {num(OBJECT_HALF_HEIGHT)}">\n      <freejoint name="{oname}_free"/>\n' + "\n".join(geoms) + "\n    </body>")
        keyq.append(f"{num(ox)} {num(oy)} {num(OBJECT_HALF_HEIGHT)} {quat_z(oyaw)}")
    for oname, (gx, gy), r in s["goals"]:
        goals.append(f'    <site name="goal_{oname}" type="cylinder" pos="{num(gx)} {num(gy)} 0.001" size="{num(r)} 0.001" rgba="0 0.8 0 0.3"/>')
    (x0, x1), (y0, y1) = s["x"], s["y"]
    asset_block = ("  <asset>\n" + "\n".join(assets) + "\n  </asset>\n") if assets else ""
    contact = s["object_obstacle_contact"]
    rule = ("an action is invalid when the robot or any object touches a static obstacle (the authors' static_collisions_allowed: false)"
            if contact == 0 else "objects may touch static obstacles, the robot may not (the authors' static_collisions_allowed: true, blacklist [robot])")
    return f'''<!-- {name} (the paper's {s["paper"]}): transcribed from the authors' planner_tests@b442c44,
     data/box2d/planning_problems/{s["problem"]} and worlds/{s["world"]}, by
     scripts/make_paper_scenes.py (edit that, not this file). Robot: the authors' claw,
     mjcf/robots/claw.xml, starting at their ({num(rx)}, {num(ry)}, {num(ryaw)}), nudge yaw + pi/2.
     Contact rule: {rule}.
     Planner settings, the authors' but for goal_sample_target (scenes/README.md): {PARAMS}; a config file or
     a param flag overrides them. nudge scene v1 (README "Scene conventions"); scenes/README.md,
     "The paper's scenarios", lists every value beside the authors'. -->
<mujoco model="paper_{name}">
  <include file="../../mjcf/table.xml"/>
  <include file="../../mjcf/robots/claw.xml"/>
{asset_block}  <custom>
    <numeric name="nudge_object_obstacle_contact" data="{contact}"/>
    <text name="nudge_params" data="{PARAMS}"/>
  </custom>
  <worldbody>
    <light pos="{num((x0 + x1) / 2)} {num((y0 + y1) / 2)} 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="grid" contype="1" conaffinity="1"/>
    <!-- x in [{num(x0)}, {num(x1)}], y in [{num(y0)}, {num(y1)}] -->
    <site name="workspace" type="box" pos="{num((x0 + x1) / 2)} {num((y0 + y1) / 2)} 0.001" size="{num((x1 - x0) / 2)} {num((y1 - y0) / 2)} 0.001" rgba="0 0 1 0.05"/>
''' + ("\n".join(walls) + "\n" if walls else "") + "\n".join(goals) + "\n" + "\n".join(bodies) + f'''
  </worldbody>
  <include file="../../mjcf/robot_actuators.xml"/>
  <keyframe>
    <key name="start" qpos="{"  ".join(keyq)}"/>
  </keyframe>
</mujoco>
'''


# The claw's palm face in nudge's robot frame (mjcf/robots/claw.xml): the authors' palm bar
# ends at their y = 0.05, the claw's centroid is at their y = 0.050729.
CLAW_PUSH_FACE = 0.05 - 0.0507287449

# Calibration pushes (scenes/calibration/paper_push_<name>.xml): each paper object alone, its
# back 5 mm in front of the claw's palm, pushed straight ahead (scenes/README.md).
CALIBRATION = {"box": NORMAL_BOX, "slippery_box": SLIPPERY_BOX, "c_letter": C, "a_letter": A, "b_letter": B, "wall": WALL_OBJECT}


def calibration_xml(name, obj):
    _, polys, _, _ = obj
    _, gx, _ = body_centroid(polys)
    back = min(x for poly in polys for x, _ in poly) - gx
    s = dict(paper="calibration", problem="-", world="-", x=(-0.5, 2.5), y=(-0.6, 0.6), robot=(0.0, 0.0, -math.pi / 2), walls=[],
             objects=[(name, obj, (CLAW_PUSH_FACE + 0.005 - back, 0.0, 0.0))], goals=[], object_obstacle_contact=1)
    xml = scene_xml(f"push_{name}", s)
    head = f"""<!-- Calibration push for the paper scenes (scenes/README.md, "The paper's scenarios"): the
     authors' object {obj[0]} alone, its back 5 mm in front of the claw's palm. Not a planning
     problem (no goal). Written by scripts/make_paper_scenes.py. -->
"""
    body = xml[xml.index("<mujoco"):].replace("../../mjcf/", "../../mjcf/")
    body = body.replace('    <text name="nudge_params" data="' + PARAMS + '"/>\n', "")
    return head + body


def main():
    os.makedirs(OUT, exist_ok=True)
    for name, s in SCENARIOS.items():
        with open(os.path.join(OUT, name + ".xml"), "w") as f:
            f.write(scene_xml(name, s))
        print(f"wrote scenes/paper/{name}.xml")
    for name, obj in CALIBRATION.items():
        path = os.path.join(ROOT, "scenes", "calibration", f"paper_push_{name}.xml")
        with open(path, "w") as f:
            f.write(calibration_xml(name, obj))
        print(f"wrote scenes/calibration/paper_push_{name}.xml")


if __name__ == "__main__":
    main()
