#!/usr/bin/env python3
"""Writes scenes/clutter/clutter_NN.xml: one target box among NN movable clutter boxes, for the
cost-as-scenes-grow study (BENCHMARKS.md, "Clutter"). Deterministic from the seed: the same
seed writes the same bytes.

    python3 scripts/make_clutter_scenes.py                     # seed 1, counts 0 2 4 8 12 16
    python3 scripts/make_clutter_scenes.py --seed 7 --counts 0,8,16 --out /tmp/clutter

The family is nested: the scene with k boxes holds the first k boxes of the scene with 16, so a
row of the scaling table differs from the one before only by the boxes it adds. The layout
(scenes/README.md, "The clutter family"):
- the robot starts at (0, 0) facing +x, its finger tips 13 cm behind the target `box`
  (0.1 x 0.1, 0.2 kg, mu 0.5) at (0.3, 0); the goal is a disc of radius 0.1 at (1.45, 0);
- box i (i = 0, 1, ...) is drawn in the corridor between the target and the goal (x 0.55..1.25,
  |y| <= 0.1) when i is even and i < 8, anywhere in the clutter region (x 0.5..1.75,
  |y| <= 0.55) otherwise, so every scene with boxes has some in the target's way;
- clutter boxes are 0.07-0.12 m a side, 0.15-0.3 kg, floor mu 0.4-0.6, at a random yaw;
- placements are rejection-sampled: every box's bounding circle keeps 3 cm from every other
  box's, the target's, the goal disc and the robot's start, and stays 5 cm inside the
  workspace (x -0.45..1.95, y -0.7..0.7).
"""
import argparse
import math
import os
import random
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")

WORKSPACE = (-0.45, 1.95, -0.7, 0.7)  # x min, x max, y min, y max
TARGET = (0.3, 0.0)
TARGET_HALF = 0.05
GOAL = (1.45, 0.0)
GOAL_RADIUS = 0.1
ROBOT = (0.0, 0.0)
ROBOT_RADIUS = 0.2  # the gripper's reach (0.12 m ahead, 0.085 m to each side) and a margin
CORRIDOR = (0.55, 1.25, -0.1, 0.1)
REGION = (0.5, 1.75, -0.55, 0.55)
CLEARANCE = 0.03
WORKSPACE_MARGIN = 0.05
MAX_BOXES = 16
CORRIDOR_BOXES = 8  # boxes 0, 2, 4, 6 go in the corridor
DEFAULT_COUNTS = [0, 2, 4, 8, 12, 16]


def num(x, digits=6):
    """A float with at most `digits` decimals (1e-6 m by default), never in exponent form."""
    s = f"{x:.{digits}f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def draw_boxes(seed):
    """The 16 clutter boxes: (x, y, yaw, half x, half y, mass, mu), in order."""
    rng = random.Random(seed)
    fixed = [(TARGET[0], TARGET[1], TARGET_HALF * math.sqrt(2)), (GOAL[0], GOAL[1], GOAL_RADIUS), (ROBOT[0], ROBOT[1], ROBOT_RADIUS)]
    boxes = []
    for i in range(MAX_BOXES):
        hx, hy = rng.uniform(0.035, 0.06), rng.uniform(0.035, 0.06)
        mass, mu = rng.uniform(0.15, 0.3), rng.uniform(0.4, 0.6)
        radius = math.hypot(hx, hy)
        x0, x1, y0, y1 = CORRIDOR if (i % 2 == 0 and i < CORRIDOR_BOXES) else REGION
        for _attempt in range(100000):
            x, y, yaw = rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(-math.pi, math.pi)
            inside = (WORKSPACE[0] + WORKSPACE_MARGIN + radius <= x <= WORKSPACE[1] - WORKSPACE_MARGIN - radius
                      and WORKSPACE[2] + WORKSPACE_MARGIN + radius <= y <= WORKSPACE[3] - WORKSPACE_MARGIN - radius)
            others = fixed + [(b[0], b[1], math.hypot(b[3], b[4])) for b in boxes]
            if inside and all(math.hypot(x - ox, y - oy) >= radius + r + CLEARANCE for ox, oy, r in others):
                boxes.append((x, y, yaw, hx, hy, mass, mu))
                break
        else:
            sys.exit(f"make_clutter_scenes: seed {seed}: no free place for box {i} after 100000 draws")
    return boxes


def scene_xml(seed, count, boxes):
    name = f"clutter_{count:02d}"
    cx, cy = (WORKSPACE[0] + WORKSPACE[1]) / 2, (WORKSPACE[2] + WORKSPACE[3]) / 2
    sx, sy = (WORKSPACE[1] - WORKSPACE[0]) / 2, (WORKSPACE[3] - WORKSPACE[2]) / 2
    lines = [
        f"<!-- {name}: one target box among {count} movable clutter boxes, pushed from (0.3, 0) into the",
        f"     goal disc at (1.45, 0). Written by scripts/make_clutter_scenes.py with seed {seed} (edit",
        "     the script, not this file); scenes/README.md, \"The clutter family\". nudge scene v1. -->",
        f"<mujoco model=\"{name}\">",
        "  <include file=\"../../mjcf/table.xml\"/>",
        "  <worldbody>",
        "    <light pos=\"0.75 0 3\" dir=\"0 0 -1\" directional=\"true\"/>",
        "    <geom name=\"floor\" type=\"plane\" size=\"3 3 0.1\" material=\"grid\" contype=\"1\" conaffinity=\"1\"/>",
        f"    <!-- x in [{num(WORKSPACE[0])}, {num(WORKSPACE[1])}], y in [{num(WORKSPACE[2])}, {num(WORKSPACE[3])}] -->",
        f"    <site name=\"workspace\" type=\"box\" pos=\"{num(cx)} {num(cy)} 0.001\" size=\"{num(sx)} {num(sy)} 0.001\" rgba=\"0 0 1 0.05\"/>",
        f"    <site name=\"goal_box\" type=\"cylinder\" pos=\"{num(GOAL[0])} {num(GOAL[1])} 0.001\" size=\"{num(GOAL_RADIUS)} 0.001\" rgba=\"0 0.8 0 0.3\"/>",
        "    <include file=\"../../mjcf/robots/gripper.xml\"/>",
        f"    <body name=\"box\" pos=\"{num(TARGET[0])} {num(TARGET[1])} 0.03\">",
        "      <freejoint name=\"box_free\"/>",
        f"      <geom name=\"box_geom\" class=\"object\" type=\"box\" size=\"{num(TARGET_HALF)} {num(TARGET_HALF)} 0.03\" mass=\"0.2\" friction=\"0.5 0.005 0.0001\"/>",
        "    </body>",
    ]
    key = [f"{num(ROBOT[0])} {num(ROBOT[1])} 0", f"{num(TARGET[0])} {num(TARGET[1])} 0.03 1 0 0 0"]
    for i, (x, y, yaw, hx, hy, mass, mu) in enumerate(boxes[:count]):
        b = f"clutter_{i + 1:02d}"
        qw, qz = num(math.cos(yaw / 2), 9), num(math.sin(yaw / 2), 9)
        lines += [
            f"    <body name=\"{b}\" pos=\"{num(x)} {num(y)} 0.03\" quat=\"{qw} 0 0 {qz}\">",
            f"      <freejoint name=\"{b}_free\"/>",
            f"      <geom name=\"{b}_geom\" class=\"object\" type=\"box\" size=\"{num(hx)} {num(hy)} 0.03\" mass=\"{num(mass)}\" friction=\"{num(mu)} 0.005 0.0001\" rgba=\"0.55 0.55 0.6 1\"/>",
            "    </body>",
        ]
        key.append(f"{num(x)} {num(y)} 0.03 {qw} 0 0 {qz}")
    qpos = "  ".join(key)
    lines += [
        "  </worldbody>",
        "  <include file=\"../../mjcf/robot_actuators.xml\"/>",
        "  <keyframe>",
        f"    <key name=\"start\" qpos=\"{qpos}\"/>",
        "  </keyframe>",
        "</mujoco>",
    ]
    return name, "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=1, help="the layout's random seed (default 1, the committed scenes)")
    ap.add_argument("--counts", default=",".join(map(str, DEFAULT_COUNTS)), help="clutter box counts, comma-separated, each 0..16")
    ap.add_argument("--out", default=os.path.join(ROOT, "scenes", "clutter"), help="the folder to write (default scenes/clutter)")
    a = ap.parse_args()
    try:
        counts = [int(c) for c in a.counts.split(",")]
    except ValueError:
        sys.exit(f"make_clutter_scenes: --counts {a.counts}: expected comma-separated integers")
    if any(not 0 <= c <= MAX_BOXES for c in counts):
        sys.exit(f"make_clutter_scenes: --counts {a.counts}: each count must be in 0..{MAX_BOXES}")
    boxes = draw_boxes(a.seed)
    os.makedirs(a.out, exist_ok=True)
    for count in counts:
        name, xml = scene_xml(a.seed, count, boxes)
        with open(os.path.join(a.out, name + ".xml"), "w") as f:
            f.write(xml)
        print(os.path.join(a.out, name + ".xml"))


if __name__ == "__main__":
    main()
