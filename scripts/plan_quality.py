"""Plan quality before and after a change, cell by cell, from two benchmark record files.

    python3 scripts/plan_quality.py BEFORE.jsonl AFTER.jsonl [--algorithm slice-rrt]

For every (scene, configuration) of AFTER whose algorithm is the one given (default slice-rrt):
solved / trials in both files, then `median [first quartile, third quartile]` over solved trials
of the plan's actions and motion time (s) in BEFORE and AFTER, and of AFTER's MuJoCo steps spent
after the first solution over the steps to it. Interrupted trials are left out. The targets of the
issue "plans worth executing" are shown beside the AFTER medians (`<=` met, `>` missed).
Exits 2 on bad input.
"""
import json, sys

TARGETS = {  # scene: (actions at most, motion time at most, s)
    "slalom": (16, 16), "slalom_slippery": (13, 15), "long_slalom": (42, 43),
    "abc": (22, 25), "dual_slalom": (33, 37), "movable_wall": (10, 7),
}
ORDER = ["slalom", "slalom_slippery", "long_slalom", "movable_wall", "abc", "dual_slalom"]


def fail(message):
    print(f"plan_quality.py: {message}", file=sys.stderr)
    sys.exit(2)


def load(path, algorithm):
    cells = {}
    try:
        lines = open(path).read().splitlines()
    except OSError as e:
        fail(f"{path}: cannot read: {e}")
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            r = json.loads(line)
            if r["algorithm"] != algorithm or r["exit_reason"] == "interrupted":
                continue
            cells.setdefault((r["scene"], r["configuration"]), []).append(r)
        except (ValueError, KeyError, TypeError) as e:
            fail(f"{path}:{n}: not a benchmark record ({e})")
    return cells


def quartiles(values):
    v = sorted(values)
    if not v:
        return None
    def at(q):
        h = q * (len(v) - 1)
        lo = int(h)
        hi = min(lo + 1, len(v) - 1)
        return v[lo] + (h - lo) * (v[hi] - v[lo])
    return at(0.25), at(0.5), at(0.75)


def show(q, digits):
    return "—" if q is None else f"{q[1]:.{digits}f} [{q[0]:.{digits}f}, {q[2]:.{digits}f}]"


def main(argv):
    args = [a for a in argv if not a.startswith("--")]
    algorithm = "slice-rrt"
    if "--algorithm" in argv:
        i = argv.index("--algorithm")
        if i + 1 >= len(argv):
            fail("--algorithm needs a name")
        algorithm = argv[i + 1]
        args = [a for a in args if a != algorithm]
    if len(args) != 2:
        fail("usage: plan_quality.py BEFORE.jsonl AFTER.jsonl [--algorithm NAME]")
    before, after = load(args[0], algorithm), load(args[1], algorithm)
    print("| scene | configuration | solved, before / after | actions, before | actions, after (target) "
          "| motion time (s), before | motion time (s), after (target) | steps after / to solution, after |")
    print("| :-- | :-- | --: | --: | --: | --: | --: | --: |")
    scenes = sorted({s for s, _ in after}, key=lambda s: (ORDER.index(s) if s in ORDER else len(ORDER), s))
    for scene in scenes:
        for cfg in sorted(c for s, c in after if s == scene):
            b, a = before.get((scene, cfg), []), after[(scene, cfg)]
            bs, as_ = [r for r in b if r["solved"]], [r for r in a if r["solved"]]
            qa = quartiles([r["plan_actions"] for r in as_])
            qt = quartiles([r["plan_duration"] for r in as_])
            share = quartiles([(r["mj_steps"] - r["first_solution_mj_steps"]) / r["first_solution_mj_steps"]
                               for r in as_ if r.get("first_solution_mj_steps")])
            mark = lambda q, t: "" if t is None or q is None else f" ({'<=' if q[1] <= t else '>'} {t})"
            ta, tt = TARGETS.get(scene, (None, None))
            print(f"| `{scene}` | `{cfg}` | {len(bs)}/{len(b)} / {len(as_)}/{len(a)} "
                  f"| {show(quartiles([r['plan_actions'] for r in bs]), 0)} | {show(qa, 0)}{mark(qa, ta)} "
                  f"| {show(quartiles([r['plan_duration'] for r in bs]), 1)} | {show(qt, 1)}{mark(qt, tt)} "
                  f"| {show(share, 2)} |")


if __name__ == "__main__":
    main(sys.argv[1:])
