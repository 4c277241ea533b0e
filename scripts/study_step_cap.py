"""Carries a study run under a wall-clock cap over to a step cap, keeping only what is exact.

    python3 scripts/study_step_cap.py STEP_CAP IN.jsonl OUT.jsonl [--need-steps]

A trial's record is a function of its seed, its settings and the caps. Under a step cap S and no
time cap, a trial that the time cap did not stop and whose search stayed below S steps runs the
same way (the cap is checked before each iteration, against the steps so far), so its record
is kept, with `time_cap_s` 0 and `step_cap` S. Dropped, to be run again with
`nudge bench run --time-cap 0 --step-cap S --resume`: trials the time cap stopped, interrupted
ones, and those whose search reached S steps (or may have: a solved record written before
`first_solution_mj_steps` existed is kept only when its whole run stayed below S).
With --need-steps, solved records without `first_solution_mj_steps` are dropped too, so that
the re-run gives every trial its MuJoCo steps to the first solution (the report's steps
headline). Wall-clock fields are kept as measured: they come from the machine that ran the trial.

IN may already be a study under the step cap S (OUT may be IN, which is replaced only once OUT
is complete; do not run this while a `bench run` appends to IN): its records that ran under S
and no time cap are kept as they are, except interrupted ones and, with --need-steps, solved ones
without `first_solution_mj_steps`. A record that another step cap stopped is dropped.
"""
import collections, json, os, sys

def search_steps(r):
    """Steps of the search, or an upper bound on them (the whole run's steps, for a solved record
    written before `first_solution_mj_steps` existed)."""
    if r["solved"]:
        return r.get("first_solution_mj_steps") if r.get("first_solution_mj_steps") is not None else r["mj_steps"]
    return r["mj_steps"]

def main():
    args = [a for a in sys.argv[1:] if a != "--need-steps"]
    need_steps = len(args) < len(sys.argv) - 1
    if len(args) != 3:
        sys.exit(__doc__)
    cap, src, dst = int(args[0]), args[1], args[2]
    kept, dropped = [], collections.Counter()
    with open(src) as f:
        lines = f.readlines()
    for line in lines:
        if not line.strip():
            continue
        r = json.loads(line)
        under_this_cap = r.get("step_cap") == cap and r["time_cap_s"] == 0
        if r["exit_reason"] in ("time_limit", "interrupted"):
            dropped[r["exit_reason"]] += 1
        elif r["exit_reason"] == "step_limit" and not under_this_cap:
            dropped["another step cap"] += 1
        elif not under_this_cap and search_steps(r) >= cap:
            dropped[f"search reached {cap} steps"] += 1
        elif need_steps and r["solved"] and r.get("first_solution_mj_steps") is None:
            dropped["no steps to the first solution"] += 1
        else:
            r["time_cap_s"], r["step_cap"] = 0.0, cap
            kept.append(r)
    partial = dst + ".partial"
    with open(partial, "w") as f:
        for r in kept:
            f.write(json.dumps(r, separators=(",", ":")) + "\n")
    os.replace(partial, dst)
    print(f"{dst}: kept {len(kept)} records; dropped " + (", ".join(f"{n} ({why})" for why, n in dropped.items()) or "none"))

main()
