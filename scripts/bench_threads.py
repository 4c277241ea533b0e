"""`nudge plan --threads N` against `--threads 1`, side by side in one run.

    python3 scripts/bench_threads.py [--scenes scenes/slalom.xml,...] [--seeds 10] [--threads 2]
                                     [--param KEY=VALUE ...] [--out results/threads.jsonl]

For every scene and seed 1..S, plans once with one thread and once with N threads (the two runs
alternate, so machine load falls on both alike) with `--param shortcutters=none` (the search
alone is measured), and prints per scene the median wall-clock time to the first solution, the
median MuJoCo steps and iterations to it, solved counts, and the ratios one thread / N threads.
Each run is appended to --out as one JSON line, and a rerun of the same (scene, seed, threads)
also checks that the plan is the same (determinism). Exits 2 on bad input, 1 when a rerun
differs.
"""
import argparse, json, os, statistics, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NUDGE = os.path.join(ROOT, "target", "release", "nudge")


def fail(message):
    print(f"bench_threads.py: {message}", file=sys.stderr)
    sys.exit(2)


def plan(scene, seed, threads, params, tmp):
    out = os.path.join(tmp, f"plan_{threads}_{seed}.json")
    cmd = [NUDGE, "plan", scene, "--seed", str(seed), "--threads", str(threads), "--time-limit", "0",
           "--step-limit", "5000000", "--param", "shortcutters=none", "--out", out, "--quiet"]
    for p in params:
        cmd += ["--param", p]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        fail(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr.strip()}")
    p = json.load(open(out))
    s = p["stats"]
    actions = [(a["ctrl"], a["push_steps"]) for a in p["actions"]]
    return {
        "scene": os.path.basename(scene)[:-4], "seed": seed, "threads": threads, "solved": p["solved"],
        "first_solution_time_s": s["first_solution_time_s"], "first_solution_mj_steps": s["first_solution_mj_steps"],
        "first_solution_iteration": s["first_solution_iteration"], "planning_time_s": s["planning_time_s"],
        "actions": actions,
    }


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", default="scenes/slalom.xml,scenes/long_slalom.xml,scenes/abc.xml")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--param", action="append", default=[])
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    if a.seeds < 1 or a.threads < 2:
        fail("need --seeds >= 1 and --threads >= 2")
    if not os.path.exists(NUDGE):
        fail(f"{NUDGE} is missing: run cargo build --release first")
    scenes = [s for s in a.scenes.split(",") if s]
    for s in scenes:
        if not os.path.isfile(s):
            fail(f"{s}: no such scene file")
    seen = {}
    if a.out and os.path.exists(a.out):
        for line in open(a.out):
            r = json.loads(line)
            seen[(r["scene"], r["seed"], r["threads"], tuple(r.get("params", [])))] = r["actions"]
    differs = 0
    print("| scene | solved (1 / N) | time to first solution, s (1 / N) | ratio | MuJoCo steps (1 / N) | ratio | iterations (1 / N) |")
    print("| :-- | --: | --: | --: | --: | --: | --: |")
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            runs = {1: [], a.threads: []}
            for seed in range(1, a.seeds + 1):
                for t in (1, a.threads):
                    r = plan(scene, seed, t, a.param, tmp)
                    r["params"] = a.param
                    key = (r["scene"], seed, t, tuple(a.param))
                    if key in seen and json.loads(json.dumps(r["actions"])) != seen[key]:
                        print(f"bench_threads.py: {r['scene']} seed {seed} threads {t}: the plan differs from the one in {a.out}", file=sys.stderr)
                        differs += 1
                    if a.out:
                        with open(a.out, "a") as f:
                            f.write(json.dumps(r) + "\n")
                    runs[t].append(r)
            one, many = runs[1], runs[a.threads]
            def med(rs, k):
                # Unsolved runs count as their whole planning time / step cap (a censored median).
                return median([r[k] if r["solved"] else float("inf") for r in rs])
            t1, tn = med(one, "first_solution_time_s"), med(many, "first_solution_time_s")
            s1, sn = med(one, "first_solution_mj_steps"), med(many, "first_solution_mj_steps")
            i1, i_n = med(one, "first_solution_iteration"), med(many, "first_solution_iteration")
            name = os.path.basename(scene)[:-4]
            print(f"| `{name}` | {sum(r['solved'] for r in one)}/{len(one)} / {sum(r['solved'] for r in many)}/{len(many)} | "
                  f"{t1:.2f} / {tn:.2f} | {t1 / tn:.2f} | {s1:,.0f} / {sn:,.0f} | {s1 / sn:.2f} | {i1:.0f} / {i_n:.0f} |", flush=True)
    sys.exit(1 if differs else 0)


if __name__ == "__main__":
    main()
