"""Compares two benchmark record files trial by trial on what the machine cannot change.

    python3 scripts/records_diff.py A.jsonl B.jsonl

A trial's search is a function of its seed, its settings and its caps, so two runs of the same
trial, on any machines, must agree on the fields below. Wall-clock fields differ by machine and
load, and so may everything after the first solution: shortcutting has a wall-clock bound
(`shortcut_time_s`), which bounds the plan after shortcutting and the run's total steps and
propagations. Trials are matched by (scene, configuration, trial); interrupted trials are
skipped. Caps are not compared: a trial that no cap stopped runs the same under any caps (which
is how scripts/study_step_cap.py carries records over), and one that a cap stopped differs. Exits 1 when a matched trial differs, with one line per difference.
"""
import json, sys

SEARCH_FIELDS = [
    "seed", "max_iterations", "physics", "solved", "first_solution_iteration",
    "nodes", "slices", "plan_actions_before_shortcut", "plan_duration_before_shortcut",
]
# Present only in records written after they were introduced: compared when both have them.
NEWER_FIELDS = ["first_solution_mj_steps", "first_solution_propagations"]


def trials(path):
    out = {}
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                r = json.loads(line)
            except json.JSONDecodeError as e:
                sys.exit(f"{path}:{n}: not a JSON record: {e}")
            if r.get("exit_reason") != "interrupted":
                out[(r["scene"], r["configuration"], r["trial"])] = r
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = trials(sys.argv[1]), trials(sys.argv[2])
    common = sorted(a.keys() & b.keys())
    differences, differing = [], set()
    for key in common:
        ra, rb = a[key], b[key]
        # An unsolved run has no shortcutting, so its whole-run counts are search counts too.
        fields = SEARCH_FIELDS + (["iterations", "propagations", "mj_steps"] if not ra["solved"] else ["iterations"])
        fields += [f for f in NEWER_FIELDS if ra.get(f) is not None and rb.get(f) is not None]
        for f in fields:
            if ra.get(f) != rb.get(f):
                differences.append(f"{key[0]} {key[1]} trial {key[2]}: {f} {ra.get(f)!r} against {rb.get(f)!r}")
                differing.add(key)
    for d in differences:
        print(d)
    print(f"{len(common)} trials in both ({len(a)} and {len(b)} in all): {len(common) - len(differing)} the same, {len(differing)} different")
    sys.exit(1 if differences else 0)


main()
