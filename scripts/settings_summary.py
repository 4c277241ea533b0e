"""The table of scripts/bench_settings.sh from its records: results/settings/<variant>.jsonl.

    python3 scripts/settings_summary.py [VARIANT...]

The first variant is the reference; without arguments: `default`, then every other records file
there, by name.
"""
import json, pathlib, sys

folder = pathlib.Path("results/settings")
names = sys.argv[1:] or ["default"] + sorted(p.stem for p in folder.glob("*.jsonl") if p.stem != "default")
rows = {}
for name in names:
    for line in open(folder / f"{name}.jsonl"):
        r = json.loads(line)
        rows.setdefault((r["scene"], r["configuration"]), {}).setdefault(name, []).append(r)

def search(r):
    """Steps, propagations and iterations of the search (shortcutting left out)."""
    if r["solved"]:
        return r["first_solution_mj_steps"], r["first_solution_propagations"], r["first_solution_iteration"]
    return r["mj_steps"], r["propagations"], r["iterations"]

def censored_median(rs):
    solved = sorted(r["first_solution_mj_steps"] for r in rs if r["solved"])
    need = (len(rs) + 1) // 2
    return f"{solved[need - 1] / 1e3:.0f} k" if len(solved) >= need else "-"

print("| scene | configuration | variant | solved | steps / propagation | steps / iteration | vs default | median steps to solution | ms / iteration | vs default |")
print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|")
for (scene, config), by in sorted(rows.items()):
    base = None
    for name in names:
        rs = by.get(name)
        if not rs:  # a variant not run (yet) for this cell
            continue
        steps = sum(search(r)[0] for r in rs)
        props = sum(search(r)[1] for r in rs)
        its = sum(search(r)[2] for r in rs)
        secs = sum(r["first_solution_time_s"] if r["solved"] else r["planning_time_s"] for r in rs)
        per_it, ms = steps / its, 1e3 * secs / its
        base = base or (per_it, ms)
        solved = sum(r["solved"] for r in rs)
        print(f"| {scene} | {config} | {name} | {solved}/{len(rs)} | {steps / props:.0f} | {per_it:.0f} | {per_it / base[0]:.3f} | {censored_median(rs)} | {ms:.1f} | {ms / base[1]:.3f} |")
