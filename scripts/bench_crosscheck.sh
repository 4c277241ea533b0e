#!/usr/bin/env bash
# Plan robustness across engines and contact models (BENCHMARKS.md section 10): plans made in
# MuJoCo, replayed open loop (`nudge crosscheck`) in rapier and in MuJoCo under other contact
# models (elliptic cone, condim 4, condim 6, every object's friction +20 % and -20 %), and plans
# made in rapier replayed in MuJoCo. Per scene, plan engine and variant, `nudge bench transfer`
# turns the records into the open-loop transfer rate (every action still valid and every target
# in its goal) among the solved plans, with 95 % Wilson intervals.
#   scripts/bench_crosscheck.sh [SEEDS] [STEP_LIMIT] [SCENE[:STEPS]...]
# Defaults: seeds 1..8, a search budget of 1000000 steps (shortcutting with the planner's own
# budget, as many steps as the search took), the six shipped slalom/wall/abc scenes, abc and dual_slalom with 5000000
# (their searches need a few million steps: within one million dual_slalom solved none of 8).
# SCENE:STEPS gives a scene its own budget. The budget is in steps, not seconds, so that the
# same seeds give the same plans on any machine; each record carries its plan's budget. Plans
# are planned on one thread; the default study takes about 50 minutes of one core (44 of them
# planning), and parts of it may run side by side into one folder when their scenes differ.
# Writes $OUT/plans/<scene>.<engine>.<seed>.plan.json, $OUT/checks/*.json (crosscheck reports),
# $OUT/records.jsonl (one line per plan and variant), $OUT/transfer.md (the table) and, per scene,
# $OUT/<scene>.mujoco.<seed>.rapier.svg (the crosscheck picture of its first solved MuJoCo plan
# replayed in rapier); OUT is
# results/crosscheck unless NUDGE_CROSSCHECK_OUT says otherwise. Finished plans and checks are
# kept: a second run goes on where the first stopped (delete the folder to start afresh).
# NUDGE_BIN names the nudge binary (default: target/release/nudge, built first).
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-8}"
step_limit="${2:-1000000}"
shift 2 2>/dev/null || shift $#
scenes=("$@")
(( ${#scenes[@]} )) || scenes=(scenes/slalom.xml scenes/slalom_slippery.xml scenes/long_slalom.xml scenes/movable_wall.xml scenes/abc.xml:5000000 scenes/dual_slalom.xml:5000000)
# SCENE:STEPS -> the scene's own budget. Files and records are named by the scene's file name,
# so two scenes must not share one (scenes/slalom.xml and scenes/paper/slalom.xml: run them into
# two NUDGE_CROSSCHECK_OUT folders).
declare -A budget=() seen=()
for i in "${!scenes[@]}"; do
    entry="${scenes[$i]}"
    if [[ "$entry" == *.xml:* ]]; then
        scenes[$i]="${entry%:*}"
        budget["${entry%:*}"]="${entry##*:}"
    fi
    scene="${scenes[$i]}"
    name="$(basename "$scene" .xml)"
    [[ -f "$scene" ]] || { echo "scripts/bench_crosscheck.sh: $scene: no such scene" >&2; exit 2; }
    [[ "${budget[$scene]:-$step_limit}" =~ ^[0-9]+$ ]] || { echo "scripts/bench_crosscheck.sh: $entry: the budget must be a whole number of steps" >&2; exit 2; }
    [[ -z "${seen[$name]:-}" ]] || { echo "scripts/bench_crosscheck.sh: $scene and ${seen[$name]} have the same name '$name'; run them into two NUDGE_CROSSCHECK_OUT folders" >&2; exit 2; }
    seen[$name]="$scene"
done
out="${NUDGE_CROSSCHECK_OUT:-results/crosscheck}"
if [[ -z "${NUDGE_BIN:-}" ]]; then
    cargo build --release --locked --quiet
    nudge=./target/release/nudge
else
    nudge="$NUDGE_BIN"
fi
python=python3
[[ -x .venv/bin/python ]] && python=.venv/bin/python
mkdir -p "$out/plans" "$out/checks"
# The wall-clock cap off: only the step budgets bind, so the plans do not depend on the load.
plan_flags=(--threads 1 --time-limit 0 --param shortcut_time_s=0 --quiet)

# The variants of a MuJoCo plan's replay, name|flags; FRICTION_UP and FRICTION_DOWN are filled
# in per scene from its objects' frictions.
mujoco_variants=(
    "rapier|--against rapier"
    "elliptic|--against mujoco --cone elliptic"
    "condim4|--against mujoco --condim 4"
    "condim6|--against mujoco --condim 6"
    "friction+20|--against mujoco FRICTION_UP"
    "friction-20|--against mujoco FRICTION_DOWN"
)
rapier_variants=("mujoco|--against mujoco")

# --object-friction NAME=MU*FACTOR for every object of a scene.
friction_flags() {
    "$nudge" inspect "$1" --json | "$python" -c '
import json, sys
factor = float(sys.argv[1])
for o in json.load(sys.stdin)["objects"]:
    print("--object-friction %s=%.6g" % (o["name"], o["friction"] * factor), end=" ")
' "$2"
}

for scene in "${scenes[@]}"; do
    name="$(basename "$scene" .xml)"
    up="$(friction_flags "$scene" 1.2)"
    down="$(friction_flags "$scene" 0.8)"
    for engine in mujoco rapier; do
        for seed in $(seq 1 "$seeds"); do
            plan="$out/plans/$name.$engine.$seed.plan.json"
            if [[ ! -f "$plan" ]]; then
                status=0
                "$nudge" plan "$scene" --engine "$engine" --seed "$seed" --step-limit "${budget[$scene]:-$step_limit}" "${plan_flags[@]}" --out "${plan%.json}.partial.json" || status=$?
                if (( status > 1 )); then
                    echo "scripts/bench_crosscheck.sh: nudge plan $scene --engine $engine --seed $seed failed (exit $status)" >&2
                    exit "$status"
                fi
                mv "${plan%.json}.partial.json" "$plan"
            fi
            if [[ "$engine" == mujoco ]]; then variants=("${mujoco_variants[@]}"); else variants=("${rapier_variants[@]}"); fi
            for v in "${variants[@]}"; do
                variant="${v%%|*}"
                flags="${v#*|}"
                flags="${flags/FRICTION_UP/$up}"
                flags="${flags/FRICTION_DOWN/$down}"
                check="$out/checks/$name.$engine.$seed.$variant.json"
                [[ -f "$check" ]] && continue
                # shellcheck disable=SC2086 # the flags are words
                "$nudge" crosscheck "$plan" $flags --json > "$check.partial"
                mv "$check.partial" "$check"
            done
        done
    done
done

# One record per plan and variant: the plan's own outcome and the replay's, in the order of
# the scenes and variants above.
order="$(for v in "${mujoco_variants[@]}" "${rapier_variants[@]}"; do printf '%s,' "${v%%|*}"; done)"
"$python" - "$out" "$order" "${scenes[@]}" <<'EOF'
import json, os, sys
out, variants, scenes = sys.argv[1], sys.argv[2].strip(",").split(","), sys.argv[3:]
names = [os.path.basename(s)[:-len(".xml")] for s in scenes]
lines = []
for f in sorted(os.listdir(os.path.join(out, "checks"))):
    if not f.endswith(".json"):
        continue
    scene, engine, seed, variant = f[:-len(".json")].split(".", 3)
    if scene not in names:
        continue
    plan = json.load(open(os.path.join(out, "plans", f"{scene}.{engine}.{seed}.plan.json")))
    r = json.load(open(os.path.join(out, "checks", f)))
    targets = [o["position_m"] for a in r["actions"] for o in a["objects"] if o["target"]]
    lines.append({
        "scene": scene,
        "plan_engine": engine,
        "seed": int(seed),
        "variant": variant,
        "against": r["against"],
        "physics": r["physics"],
        "plan_solved": plan["solved"],
        "actions": len(plan["actions"]),
        "step_limit": plan["stats"]["params"]["step_limit"],
        "all_valid": r["all_valid"],
        "solved_against": r["solved_against"],
        "first_invalid": next((a["index"] for a in r["actions"] if not a["valid"]), None),
        "first_target_divergence": r["first_target_divergence"],
        "max_target_divergence_m": max(targets, default=0.0),
    })
order = {n: i for i, n in enumerate(names)}
lines.sort(key=lambda l: (order[l["scene"]], l["plan_engine"], variants.index(l["variant"]), l["seed"]))
with open(os.path.join(out, "records.jsonl"), "w") as fh:
    for l in lines:
        fh.write(json.dumps(l, sort_keys=True) + "\n")
EOF
# A picture per scene: its first solved MuJoCo plan and that plan's replay in rapier.
for scene in "${scenes[@]}"; do
    name="$(basename "$scene" .xml)"
    for seed in $(seq 1 "$seeds"); do
        plan="$out/plans/$name.mujoco.$seed.plan.json"
        if "$python" -c 'import json, sys; sys.exit(0 if json.load(open(sys.argv[1]))["solved"] else 1)' "$plan"; then
            "$nudge" crosscheck "$plan" --against rapier --picture "$out/$name.mujoco.$seed.rapier.svg" > /dev/null 2>&1
            break
        fi
    done
done
"$nudge" bench transfer "$out/records.jsonl" --out "$out/transfer.md"
