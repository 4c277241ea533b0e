"""Shortcut the same searches with several shortcutter chains, side by side.

    python3 scripts/bench_reshortcut.py --records results/paper.jsonl [--configuration slice-rrt:learned]
        [--scenes abc,dual_slalom,...] [--trials 5] [--chains naive carry,naive,steer,oracle ...]
        [--scene-dir scenes/paper] [--jobs 2] [--out results/reshortcut.jsonl]

For each scene, takes the first T solved trials of the configuration in a `bench run` records
file, plans each trial's seed again with `shortcutters=none` (one thread, `--time-limit 0`, the
record's step cap and iteration budget) and checks that the search is the recorded one (same first-solution
iteration and MuJoCo steps). Then it shortcuts that raw plan with `nudge shortcut` once per
chain (`--param shortcutters=CHAIN`, the default budget: `shortcut_step_ratio` times the
search's steps) and prints per scene and chain the median plan actions and motion time. Each
trial is one JSON line in --out. `nudge shortcut` draws from the plan's seed afresh where
`bench run` goes on with the search's random stream, so a chain's figures here need not equal
the records' for that chain. Exits 2 on bad input, 1 when a search is not the recorded one.
"""
import argparse, json, os, statistics, subprocess, sys, tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NUDGE = os.path.join(ROOT, "target", "release", "nudge")


def fail(message):
    print(f"bench_reshortcut.py: {message}", file=sys.stderr)
    sys.exit(2)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr.strip()}")


def trial(scene_file, record, chains, tmp):
    seed = record["seed"]
    raw = os.path.join(tmp, f"{record['scene']}_{seed}_raw.json")
    run([NUDGE, "plan", scene_file, "--seed", str(seed), "--threads", "1", "--time-limit", "0",
         "--step-limit", str(record.get("step_cap") or 0), "--iterations", str(record.get("max_iterations") or 10000),
         "--algorithm", record["algorithm"], "--guidance", record["guidance"],
         "--param", "shortcutters=none", "--out", raw, "--quiet"])
    s = json.load(open(raw))["stats"]
    out = {"scene": record["scene"], "configuration": record["configuration"], "trial": record["trial"],
           "seed": seed, "first_solution_iteration": s["first_solution_iteration"],
           "first_solution_mj_steps": s["first_solution_mj_steps"],
           "same_search": s["first_solution_iteration"] == record["first_solution_iteration"]
           and s["first_solution_mj_steps"] == record["first_solution_mj_steps"],
           "raw_actions": s["plan_actions"], "raw_duration": s["plan_duration"],
           "recorded_actions": record["plan_actions"], "chains": {}}
    for i, chain in enumerate(chains):
        short = os.path.join(tmp, f"{record['scene']}_{seed}_{i}.json")
        run([NUDGE, "shortcut", raw, "--param", f"shortcutters={chain}", "--out", short, "--quiet"])
        c = json.load(open(short))["stats"]
        out["chains"][chain] = {"plan_actions": c["plan_actions"], "plan_duration": round(c["plan_duration"], 3),
                                "mj_steps": c["shortcut"]["mj_steps"], "budget_steps": c["shortcut"]["budget_steps"]}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--records", required=True)
    ap.add_argument("--configuration", default="slice-rrt:learned")
    ap.add_argument("--scenes", default="abc,dual_slalom,obstacle_wall,slalom_slippery")
    ap.add_argument("--scene-dir", default=os.path.join(ROOT, "scenes", "paper"))
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--chains", nargs="+", default=["naive", "carry,naive,steer,oracle"])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    if a.trials < 1 or a.jobs < 1:
        fail("need --trials >= 1 and --jobs >= 1")
    if not os.path.exists(NUDGE):
        fail(f"{NUDGE} is missing: run cargo build --release first")
    try:
        records = [json.loads(line) for line in open(a.records) if line.strip()]
    except (OSError, ValueError) as e:
        fail(f"{a.records}: {e}")
    jobs = []
    for scene in [s for s in a.scenes.split(",") if s]:
        scene_file = os.path.join(a.scene_dir, scene + ".xml")
        if not os.path.exists(scene_file):
            fail(f"{scene_file}: no such scene")
        solved = [r for r in records if r.get("scene") == scene and r.get("configuration") == a.configuration and r.get("solved")]
        if not solved:
            fail(f"{a.records}: no solved trial of {a.configuration} on {scene}")
        jobs += [(scene_file, r) for r in sorted(solved, key=lambda r: r["trial"])[: a.trials]]
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda j: trial(j[0], j[1], a.chains, tmp), jobs))
    if a.out:
        with open(a.out, "a") as f:
            for r in results:
                f.write(json.dumps(r) + "\n")
    print("| scene | trials | raw actions | " + " | ".join(f"`{c}` actions / motion s" for c in a.chains) + " |")
    print("| :-- | --: | --: | " + " | ".join("--:" for _ in a.chains) + " |")
    for scene in dict.fromkeys(r["scene"] for r in results):
        rs = [r for r in results if r["scene"] == scene]
        cells = []
        for c in a.chains:
            acts = [r["chains"][c]["plan_actions"] for r in rs]
            durs = [r["chains"][c]["plan_duration"] for r in rs]
            cells.append(f"{statistics.median(acts):g} / {statistics.median(durs):.1f} ({', '.join(map(str, acts))})")
        raw = statistics.median(r["raw_actions"] for r in rs)
        print(f"| `{scene}` | {len(rs)} | {raw:g} | " + " | ".join(cells) + " |")
    differ = [r for r in results if not r["same_search"]]
    for r in differ:
        print(f"bench_reshortcut.py: {r['scene']} trial {r['trial']}: the search is not the recorded one", file=sys.stderr)
    sys.exit(1 if differ else 0)


if __name__ == "__main__":
    main()
