#!/usr/bin/env python3
"""The paper scenes' study beside the authors' only published figures.

    python3 scripts/paper_comparison.py results/paper.jsonl

The authors' figures are the medians of the 13 solved runs per scenario they recorded for their
videos (planner_tests, video_trajectories/<scenario>/solution*): iterations and seconds to a
solution, and plan actions after naive shortcutting. Those runs were picked, so they lean
towards success; the number of runs behind them is not recorded. nudge's figures are over all
trials: success within the budget, and medians over the solved trials.
"""
import json
import os
import statistics
import sys
from collections import defaultdict

# scene -> (authors' median iterations, seconds, plan actions), from the recorded solutions
AUTHORS = {
    "slalom": (258, 3.1, 11),
    "slalom_slippery": (449, 5.2, 13),
    "long_slalom": (550, 7.0, 21),
    "dual_slalom": (1674, 25, 32),
    "abc": (825, 21, 29),
    "obstacle_wall": (364, 11, 15),
    "door": (None, None, None),
}
ORDER = ["slice-rrt:learned", "slice-rrt:simple", "hybrid-rrt:learned", "hybrid-rrt:simple", "rrt"]


def median(xs):
    return statistics.median(xs) if xs else None


def fmt(x, digits=0):
    if x is None:
        return "—"
    return f"{x:.{digits}f}" if digits else f"{x:.0f}"


def read(path):
    """The records of a file, by (scene, configuration); exits 2 naming the file when it is not one."""
    cells = defaultdict(list)
    n = 0
    try:
        with open(path) as f:
            for n, line in enumerate(f, 1):
                if line.strip():
                    r = json.loads(line)
                    if r.get("exit_reason") != "interrupted":
                        cells[(r["scene"], r["configuration"])].append(r)
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as e:
        where = f" line {n}" if n else ""
        print(f"{os.path.basename(sys.argv[0])}: {path}{where}: not a records file ({e})", file=sys.stderr)
        sys.exit(2)
    return cells


def main(path):
    cells = read(path)
    configs = [c for c in ORDER if any(k[1] == c for k in cells)] + sorted({k[1] for k in cells} - set(ORDER))
    print("| scene | configuration | solved | iterations to a first solution | seconds | MuJoCo steps | plan actions |")
    print("| :-- | :-- | --: | --: | --: | --: | --: |")
    for scene, (it, sec, actions) in AUTHORS.items():
        if not any(k[0] == scene for k in cells):
            continue
        if it is not None:
            print(f"| `{scene}` | **authors** (13 recorded solved runs) | 13 / 13 (picked) | {it} | {sec} | — | {actions} |")
        for c in configs:
            rs = cells.get((scene, c), [])
            if not rs:
                continue
            solved = [r for r in rs if r["solved"]]
            its = median([r["first_solution_iteration"] for r in solved])
            secs = median([r["first_solution_time_s"] for r in solved])
            steps = median([r["first_solution_mj_steps"] for r in solved])
            acts = median([r["plan_actions"] for r in solved])
            # A median of an even count can end in .5; rounding it would hide half an action.
            half = lambda x: fmt(x, 1) if x is not None and x % 1 else fmt(x)
            print(f"| `{scene}` | `{c}` | {len(solved)} / {len(rs)} | {half(its)} | {fmt(secs, 1)} | {half(steps)} | {half(acts)} |")


if __name__ == "__main__":
    if len(sys.argv) > 2 or (len(sys.argv) == 2 and sys.argv[1].startswith("-")):
        print("usage: " + __doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1] if len(sys.argv) > 1 else "results/paper.jsonl")
