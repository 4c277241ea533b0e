#!/usr/bin/env python3
"""Two studies of the paper scenes side by side, and slice-rrt:learned against issue 19's targets.

    python3 scripts/paper_before_after.py results/paper.jsonl results/aside/paper_held_0.6s.jsonl
    python3 scripts/paper_before_after.py AFTER.jsonl BEFORE.jsonl --labels "first models,retrained"

Prints two Markdown tables (BENCHMARKS.md §8.1, §8.3): every cell with at least `--min-trials`
(20) trials in the first file, before (second file, the same trials) -> after (first file): solved trials, median iterations, censored
median MuJoCo steps (an unsolved trial counts above every solved one), median plan actions and
motion time, the solved column headed by `--labels BEFORE,AFTER` (default "0.6 s,0.9 s"); then slice-rrt:learned of the first file against the authors' recorded medians
(scripts/paper_comparison.py) and against hybrid-rrt:simple. Exits 2 naming a file that is not
a records file.
"""
import argparse
import statistics as st
import sys

import paper_comparison

# The authors' recorded medians and the records reader are paper_comparison.py's.
AUTHORS = {scene: (iterations, actions) for scene, (iterations, _, actions) in paper_comparison.AUTHORS.items()}
CONFIGS = ("slice-rrt:learned", "slice-rrt:simple", "hybrid-rrt:simple")
INF = float("inf")


def censored(v):
    return st.median(r["first_solution_mj_steps"] if r["solved"] else INF for r in v)


def median(v, key):
    solved = [r[key] for r in v if r["solved"]]
    return st.median(solved) if solved else None


def fmt(x, digits=0):
    if x is None:
        return "—"
    if x == INF:
        return "unsolved"
    return f"{x:,.{digits}f}"


def half(x):
    """A median of an even count can end in .5: keep the half."""
    return fmt(x, 1 if x is not None and x % 1 else 0)


def main(after_path, before_path, labels, min_trials):
    after, before = paper_comparison.read(after_path), paper_comparison.read(before_path)
    solved = lambda v: sum(r["solved"] for r in v)
    print(f"| scene | configuration | solved, {labels[0]} / {labels[1]} | iterations | censored median steps | plan actions (naive) | motion s |")
    print("| :-- | :-- | --: | --: | --: | --: | --: |")
    for scene in AUTHORS:
        for c in CONFIGS:
            b = after.get((scene, c), [])
            trials = {r["trial"] for r in b}
            a = [r for r in before.get((scene, c), []) if r["trial"] in trials]
            if len(b) < min_trials or not a:
                continue
            pairs = [(fmt(median(a, "first_solution_iteration")), fmt(median(b, "first_solution_iteration"))),
                     (fmt(censored(a)), fmt(censored(b))),
                     (half(median(a, "plan_actions")), half(median(b, "plan_actions"))),
                     (fmt(median(a, "plan_duration"), 1), fmt(median(b, "plan_duration"), 1))]
            print(f"| `{scene}` | `{c}` | {solved(a)} / {solved(b)} | " + " | ".join(f"{x} → {y}" for x, y in pairs) + " |")
    print()
    print("| scene | iterations ≤ authors' | plan actions ≤ authors' | success ≥ 0.9 | vs hybrid-rrt:simple, censored MuJoCo steps (≥ 2x) |")
    print("| :-- | :-- | :-- | :-- | :-- |")
    for scene, (authors_it, authors_actions) in AUTHORS.items():
        v, h = after.get((scene, "slice-rrt:learned"), []), after.get((scene, "hybrid-rrt:simple"), [])
        if not v:
            continue
        it, actions = median(v, "first_solution_iteration"), median(v, "plan_actions")
        verdict = lambda ok: "met" if ok else "missed"
        if authors_it is None:
            its = f"{fmt(it)} (no authors' runs)"
        else:
            its = f"{fmt(it)} {'≤' if it <= authors_it else '>'} {fmt(authors_it)}: {verdict(it <= authors_it)}"
        if authors_actions is None:
            acts = half(actions)
        else:
            acts = f"{half(actions)} {'≤' if actions <= authors_actions else '>'} {authors_actions}: {verdict(actions <= authors_actions)}"
        success = f"{solved(v)}/{len(v)}: {verdict(solved(v) >= 0.9 * len(v))}"
        if len(h) < 20:
            hybrid = "hybrid-rrt not run again (§8.2: 0.6 s)"
        else:
            hs, ls = censored(h), censored(v)
            tail = f" (hybrid solved {solved(h)} of {len(h)}): "
            if ls == INF:
                hybrid = "not shown (both censored medians unsolved)"
            elif hs == INF:
                # Beyond its shortest unsolved run, which ran to the cap.
                hybrid = f"> {min(r['mj_steps'] for r in h if not r['solved']) / ls:.1f}x less" + tail + "met"
            else:
                r = hs / ls
                hybrid = (f"{r:.1f}x less" if r >= 1 else f"hybrid needs {r:.2f}x slice-rrt's") + tail + verdict(r >= 2)
        print(f"| {scene} | {its} | {acts} | {success} | {hybrid} |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description="Two studies of the paper scenes side by side (BENCHMARKS.md §8.1).")
    ap.add_argument("after", help="the records of the later study")
    ap.add_argument("before", help="the records of the earlier study")
    ap.add_argument("--labels", default="0.6 s,0.9 s", help="BEFORE,AFTER: the solved column's heading")
    ap.add_argument("--min-trials", type=int, default=20, help="leave out cells with fewer trials in AFTER")
    args = ap.parse_args()
    labels = args.labels.split(",")
    if len(labels) != 2 or not all(x.strip() for x in labels):
        ap.error(f"--labels '{args.labels}': expected BEFORE,AFTER")
    main(args.after, args.before, [x.strip() for x in labels], args.min_trials)
