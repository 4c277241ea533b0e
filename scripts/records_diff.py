"""Compares two benchmark record files trial by trial on what the machine cannot change.

    python3 scripts/records_diff.py A.jsonl B.jsonl

A trial's search is a function of its seed, its settings and its caps, so two runs of the same
trial, on any machines, must agree on the fields below. Wall-clock fields differ by machine and
load. Everything after the first solution is left out too: shortcutting is bounded by MuJoCo
steps and so is the same on any machine, but records made with another version of the
shortcutters (or before their step budget, when a wall-clock bound ended them) differ there
while their searches agree. Trials are matched by (scene, configuration, trial); interrupted trials are
skipped. Caps are not compared: a trial that no cap stopped runs the same under any caps (which
is how scripts/study_step_cap.py carries records over). Not compared either: trials the time cap
stopped in either file (where a wall-clock cap stops depends on the machine), and trials a step
cap stopped unless both files ran them under the same step cap.

Exits 0 when every compared trial agrees, 1 when one differs (one line per difference) or none
could be compared, 2 on bad input (a file that cannot be read, a line that is not a record, or
one trial recorded twice in a file).
"""
import json, sys

SEARCH_FIELDS = [
    "seed", "max_iterations", "physics", "solved", "first_solution_iteration",
    "nodes", "slices", "plan_actions_before_shortcut", "plan_duration_before_shortcut",
]
# Present only in records written after they were introduced: compared when both have them.
NEWER_FIELDS = ["first_solution_mj_steps", "first_solution_propagations", "first_solution_transfer_moves",
                "first_solution_transit_moves", "first_solution_random_moves"]
# What nudge reads a missing field as (its serde default).
DEFAULTS = {"physics": ""}


def fail(message):
    print(f"records_diff.py: {message}", file=sys.stderr)
    sys.exit(2)


def trials(path):
    out = {}
    try:
        with open(path) as f:
            lines = f.readlines()
    except OSError as e:
        fail(f"{path}: cannot read: {e.strerror}")
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            r = json.loads(line)
            key = (r["scene"], r["configuration"], r["trial"])
        except (json.JSONDecodeError, KeyError, TypeError) as e:
            fail(f"{path}:{n}: not a benchmark record ({type(e).__name__}: {e})")
        if r.get("exit_reason") == "interrupted":
            continue
        if key in out:
            fail(f"{path}:{n}: {key[0]} {key[1]} trial {key[2]} is recorded twice")
        out[key] = r
    return out


def comparable(ra, rb):
    if "time_limit" in (ra.get("exit_reason"), rb.get("exit_reason")):
        return False
    if "step_limit" in (ra.get("exit_reason"), rb.get("exit_reason")):
        return ra.get("step_cap") == rb.get("step_cap")
    return True


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    a, b = trials(sys.argv[1]), trials(sys.argv[2])
    both = sorted(a.keys() & b.keys())
    common = [k for k in both if comparable(a[k], b[k])]
    differences, differing = [], set()
    for key in common:
        ra, rb = a[key], b[key]
        # An unsolved run has no shortcutting, so its whole-run counts are search counts too.
        fields = SEARCH_FIELDS + (["iterations", "propagations", "mj_steps"] if not ra["solved"] else ["iterations"])
        fields += [f for f in NEWER_FIELDS if ra.get(f) is not None and rb.get(f) is not None]
        for f in fields:
            va, vb = ra.get(f, DEFAULTS.get(f)), rb.get(f, DEFAULTS.get(f))
            if va != vb:
                differences.append(f"{key[0]} {key[1]} trial {key[2]}: {f} {va!r} against {vb!r}")
                differing.add(key)
    for d in differences:
        print(d)
    print(
        f"{len(both)} trials in both ({len(a)} and {len(b)} in all), {len(common)} compared: "
        f"{len(common) - len(differing)} the same, {len(differing)} different"
    )
    sys.exit(1 if differences or not common else 0)


main()
