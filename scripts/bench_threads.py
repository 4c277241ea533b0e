"""`nudge plan --threads N` against one thread, side by side in one run.

    python3 scripts/bench_threads.py [--scenes scenes/slalom.xml,...] [--seeds 10] [--threads 2]
                                     [--repeats 1] [--no-plain]
                                     [--param KEY=VALUE ...] [--out results/threads.jsonl]

For every scene and seed 1..S, plans three times, one run after the other (so machine load
falls on all alike), with `--param shortcutters=none` (the search alone is measured):
  1     one thread, one random stream (the plain search, `--threads 1`);
  1s    one thread, a stream per iteration (`--threads 1 --param iteration_streams=true`):
        the same search as N threads run, so it must give the same plan (checked);
  N     N threads.
It prints per scene the median wall-clock time to the first solution, MuJoCo steps and
iterations to it, and the ratios 1s / N (the speed-up on the same search) and 1 / N (against
the plain search). Each run is appended to --out as one JSON line. Exits 2 on bad input, 1
when N threads and 1s give different plans.

--repeats R runs 1s and N R times each, alternating (1s, N, 1s, N, ...), and takes a seed's
fastest run of each: on a shared virtual machine the same search on one idle core varies by
some 20 % from run to run, and the fastest run is the one least slowed by what else ran.
--no-plain leaves out the plain search (its columns print as nan).
"""
import argparse, json, os, statistics, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NUDGE = os.path.join(ROOT, "target", "release", "nudge")


def fail(message):
    print(f"bench_threads.py: {message}", file=sys.stderr)
    sys.exit(2)


def plan(scene, seed, mode, params, tmp):
    threads = 1 if mode == "1s" else int(mode)
    out = os.path.join(tmp, f"plan_{mode}_{seed}.json")
    cmd = [NUDGE, "plan", scene, "--seed", str(seed), "--threads", str(threads), "--time-limit", "0",
           "--step-limit", "5000000", "--param", "shortcutters=none", "--out", out, "--quiet"]
    if mode == "1s":
        cmd += ["--param", "iteration_streams=true"]
    for p in params:
        cmd += ["--param", p]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        fail(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr.strip()}")
    p = json.load(open(out))
    s = p["stats"]
    actions = [(a["ctrl"], a["push_steps"]) for a in p["actions"]]
    return {
        "scene": os.path.basename(scene)[:-4], "seed": seed, "mode": mode, "solved": p["solved"],
        "first_solution_time_s": s["first_solution_time_s"], "first_solution_mj_steps": s["first_solution_mj_steps"],
        "first_solution_iteration": s["first_solution_iteration"], "planning_time_s": s["planning_time_s"],
        "actions": actions, "qpos": [a["qpos"] for a in p["actions"]],
    }


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", default="scenes/slalom.xml,scenes/long_slalom.xml,scenes/abc.xml")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--no-plain", action="store_true")
    ap.add_argument("--param", action="append", default=[])
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    if a.seeds < 1 or a.threads < 2 or a.repeats < 1:
        fail("need --seeds >= 1, --threads >= 2 and --repeats >= 1")
    if not os.path.exists(NUDGE):
        fail(f"{NUDGE} is missing: run cargo build --release first")
    scenes = [s for s in a.scenes.split(",") if s]
    for s in scenes:
        if not os.path.isfile(s):
            fail(f"{s}: no such scene file")
    differs = 0
    n = str(a.threads)
    print(f"| scene | solved (1 / 1s / {n}) | time to first solution, s (1 / 1s / {n}) | speed-up 1s / {n} | 1 / {n} | MuJoCo steps (1 / {n}) | iterations (1 / {n}) |")
    print("| :-- | --: | --: | --: | --: | --: | --: |")
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            runs = {"1": [], "1s": [], n: []}
            for seed in range(1, a.seeds + 1):
                modes = ([] if a.no_plain else ["1"]) + ["1s", n] * a.repeats
                fastest = {}
                for mode in modes:
                    r = plan(scene, seed, mode, a.param, tmp)
                    r["params"] = a.param
                    if a.out:
                        with open(a.out, "a") as f:
                            f.write(json.dumps({k: v for k, v in r.items() if k not in ("actions", "qpos")}) + "\n")
                    if mode in fastest and fastest[mode]["qpos"] != r["qpos"]:
                        print(f"bench_threads.py: {scene} seed {seed}: two runs of mode {mode} give different plans", file=sys.stderr)
                        differs += 1
                    if mode not in fastest or (r["solved"] and r["first_solution_time_s"] < fastest[mode]["first_solution_time_s"]):
                        fastest[mode] = r
                for mode, r in fastest.items():
                    runs[mode].append(r)
                if runs["1s"][-1]["qpos"] != runs[n][-1]["qpos"]:
                    print(f"bench_threads.py: {scene} seed {seed}: {n} threads and one thread with iteration streams give different plans", file=sys.stderr)
                    differs += 1
            def med(mode, k):
                # Unsolved runs count as infinite (a censored median).
                return median([r[k] if r["solved"] else float("inf") for r in runs[mode]])
            t = {m: med(m, "first_solution_time_s") for m in runs}
            steps = {m: med(m, "first_solution_mj_steps") for m in runs}
            its = {m: med(m, "first_solution_iteration") for m in runs}
            solved = {m: f"{sum(r['solved'] for r in runs[m])}/{len(runs[m])}" for m in runs}
            name = os.path.basename(scene)[:-4]
            print(f"| `{name}` | {solved['1']} / {solved['1s']} / {solved[n]} | {t['1']:.2f} / {t['1s']:.2f} / {t[n]:.2f} | "
                  f"{t['1s'] / t[n]:.2f} | {t['1'] / t[n]:.2f} | {steps['1']:,.0f} / {steps[n]:,.0f} | {its['1']:.0f} / {its[n]:.0f} |", flush=True)
            # The speed-up on the same search, seed by seed (its median is the robust figure).
            per_seed = [x["first_solution_time_s"] / y["first_solution_time_s"] for x, y in zip(runs["1s"], runs[n]) if x["solved"] and y["solved"]]
            if per_seed:
                print(f"|   | per-seed speed-up 1s / {n}: median {median(per_seed):.2f}, range {min(per_seed):.2f} to {max(per_seed):.2f} | | | | | |", flush=True)
    sys.exit(1 if differs else 0)


if __name__ == "__main__":
    main()
