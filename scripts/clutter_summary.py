"""The tables of scripts/bench_clutter.sh from its records in results/clutter/: physics.jsonl
and physics_study_scenes.jsonl (`nudge bench-physics --compare-sleep`) and <variant>.jsonl (`nudge bench run`; `default` is
sleeping off, `sleep` is --sleep on).

    python3 scripts/clutter_summary.py [FOLDER]

Steps to a first solution are a censored median over all trials (an unsolved trial counts as
more than any solved one; "-" when half or more are unsolved). Plan length is the median over
the solved trials of the search's plan (the study runs without shortcutting). The planning step
rate is the trials' MuJoCo steps over their physics time, summed over the trials.
"""
import json, pathlib, statistics, sys

folder = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "results/clutter")
VARIANTS = [("default", "off"), ("sleep", "on")]


def boxes(scene):
    return int(pathlib.Path(scene).stem.split("_")[-1])


def read(name):
    path = folder / f"{name}.jsonl"
    return [json.loads(line) for line in open(path)] if path.exists() else []


phys = {}
for r in read("physics"):
    phys.setdefault(boxes(r["scene"]), {})["on" if "--sleep on" in r["physics"] else "off"] = r
if phys:
    print("| clutter boxes | steps / action, sleep off | on | propagate steps/s, sleep off | on | on / off |")
    print("|---:|---:|---:|---:|---:|---:|")
    for n, by in sorted(phys.items()):
        off, on = by["off"], by["on"]
        print(f"| {n} | {off['mean_steps_per_action']:.0f} | {on['mean_steps_per_action']:.0f} | {off['propagate_steps_per_s']:,.0f} | {on['propagate_steps_per_s']:,.0f} | **{on['propagate_steps_per_s'] / off['propagate_steps_per_s']:.2f}x** |")
    print()


study = read("physics_study_scenes")
if study:
    print("| study scene | steps / action, sleep off | on | propagate steps/s, sleep off | on | on / off |")
    print("|---|---:|---:|---:|---:|---:|")
    for off, on in zip(study[::2], study[1::2]):
        print(f"| {pathlib.Path(off['scene']).stem} | {off['mean_steps_per_action']:.0f} | {on['mean_steps_per_action']:.0f} | {off['propagate_steps_per_s']:,.0f} | {on['propagate_steps_per_s']:,.0f} | **{on['propagate_steps_per_s'] / off['propagate_steps_per_s']:.2f}x** |")
    print()


def censored_median(rs):
    solved = sorted(r["first_solution_mj_steps"] for r in rs if r["solved"])
    need = (len(rs) + 1) // 2 if len(rs) % 2 else len(rs) // 2 + 1
    return f"{solved[need - 1] / 1e3:,.0f} k" if len(solved) >= need else "-"


def plan_length(rs):
    lengths = [r["plan_actions"] for r in rs if r["solved"]]
    return f"{statistics.median(lengths):g}" if lengths else "-"


def rate(rs):
    secs = sum(r["physics_time_s"] for r in rs)
    return f"{sum(r['mj_steps'] for r in rs) / secs:,.0f}" if secs > 0 else "-"


cells = {}
for name, sleep in VARIANTS:
    for r in read(name):
        cells.setdefault((r["configuration"], boxes(r["scene"])), {}).setdefault(sleep, []).append(r)
if cells:
    print("| configuration | clutter boxes | solved, sleep off | on | median steps to first solution, off | on | median plan actions, off | on | planning steps/s, off | on |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for (config, n), by in sorted(cells.items()):
        off, on = by.get("off", []), by.get("on", [])
        solved = lambda rs: f"{sum(r['solved'] for r in rs)}/{len(rs)}" if rs else "-"
        med = lambda rs: censored_median(rs) if rs else "-"
        print(f"| {config} | {n} | {solved(off)} | {solved(on)} | {med(off)} | {med(on)} | {plan_length(off)} | {plan_length(on)} | {rate(off) if off else '-'} | {rate(on) if on else '-'} |")
