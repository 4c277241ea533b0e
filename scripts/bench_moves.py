"""Who moved the objects: the first solution's object moves by what each action was drawn as.

    python3 scripts/bench_moves.py [--scenes scenes/slalom.xml,...] [--guidances learned,simple]
                                   [--seeds 10] [--param KEY=VALUE ...] [--out moves.jsonl]

For every scene, guidance and seed 1..S, plans once (`--threads 1 --time-limit 0 --step-limit
5000000 --param shortcutters=none`: the search alone, the same on any machine) and reads the
plan's `stats.first_solution_object_moves`: how many of the first solution's actions that
moved an object were the policy's pushes (`transfers`), STEER transits towards a generated
robot state that pushed an object on their way (`transits`), and random controls (`random`).
Prints per scene and guidance the solved count, the summed moves of each kind over the solved
seeds, and the policy's share of them. Each run is appended to --out as one JSON line. Exits 2
on bad input.
"""
import argparse, json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NUDGE = os.path.join(ROOT, "target", "release", "nudge")


def fail(message):
    print(f"bench_moves.py: {message}", file=sys.stderr)
    sys.exit(2)


def plan(scene, guidance, seed, params, tmp):
    out = os.path.join(tmp, "plan.json")
    cmd = [NUDGE, "plan", scene, "--guidance", guidance, "--seed", str(seed), "--threads", "1", "--time-limit", "0",
           "--step-limit", "5000000", "--param", "shortcutters=none", "--out", out, "--quiet"]
    for p in params:
        cmd += ["--param", p]
    r = subprocess.run(cmd, capture_output=True, text=True)
    # 0 solved, 1 unsolved (the plan is written either way); anything else is no plan.
    if r.returncode not in (0, 1):
        fail(f"nudge plan {scene} exited {r.returncode}: {r.stderr.strip()}")
    with open(out) as f:
        plan = json.load(f)
    s = plan["stats"]
    return {"scene": scene, "guidance": guidance, "seed": seed, "solved": plan["solved"],
            "first_solution_mj_steps": s["first_solution_mj_steps"], "plan_actions_before_shortcut": s["plan_actions_before_shortcut"],
            "moves": s["first_solution_object_moves"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", default="scenes/slalom.xml,scenes/slalom_slippery.xml,scenes/movable_wall.xml")
    ap.add_argument("--guidances", default="learned,simple")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--param", action="append", default=[])
    ap.add_argument("--out")
    a = ap.parse_args()
    if not os.path.exists(NUDGE):
        fail(f"{NUDGE} is missing: run cargo build --release --locked first")
    if a.seeds < 1:
        fail("--seeds must be at least 1")
    scenes = [s for s in a.scenes.split(",") if s]
    for s in scenes:
        if not os.path.exists(s):
            fail(f"{s}: no such scene file")
    guidances = [g for g in a.guidances.split(",") if g]
    out = open(a.out, "a") if a.out else None
    print("| scene | guidance | solved | policy's transfers | transits that pushed | random | policy's share |")
    print("| :-- | :-- | --: | --: | --: | --: | --: |")
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            for g in guidances:
                total = {"transfers": 0, "transits": 0, "random": 0}
                solved = 0
                for seed in range(1, a.seeds + 1):
                    rec = plan(scene, g, seed, a.param, tmp)
                    if out:
                        out.write(json.dumps(rec) + "\n")
                        out.flush()
                    if rec["solved"]:
                        solved += 1
                        for k in total:
                            total[k] += rec["moves"][k]
                n = sum(total.values())
                share = f"{total['transfers'] / n:.0%}" if n else "-"
                print(f"| `{os.path.basename(scene)[:-4]}` | {g} | {solved}/{a.seeds} | {total['transfers']} | {total['transits']} | {total['random']} | {share} |", flush=True)


if __name__ == "__main__":
    main()
