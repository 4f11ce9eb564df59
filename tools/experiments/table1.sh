#!/usr/bin/env bash
# Table 1 of the paper: every algorithm × domain × seed with the presets (deploy/configs/,
# the paper's budgets: Platform 80 000 episodes, Goal 100 000, HFO 30 000), single-process
# (mpdqn-train, deterministic from its seed), then the preset's greedy evaluation (1000
# episodes, ε = 0, no parameter noise). Resumable: one JSON line per finished run is appended
# to the results file, and a run whose (domain, algorithm, seed, episodes, preset hash) is
# already there is skipped, so it can be run a few runs at a time over several sittings.
#   tools/experiments/table1.sh [--domains "platform goal hfo"] [--algorithms "pdqn spdqn mpdqn paddpg"]
#        [--seeds "1 2 3 4 5"] [--jobs 2] [--max_runs N] [--episodes N (override, for smoke runs)]
#        [--results docs/results/table1/results.jsonl] [--work runs/table1]
# Each line: domain, algorithm, seed, episodes, preset and its SHA-256, commit (git describe
# --dirty), greedy return mean and std, P(goal), steps to goal (per goal episode and over all
# episodes), updates, wall seconds, machine, date. Logs and metrics of each run stay in --work.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
domains="platform goal hfo" algorithms="pdqn spdqn mpdqn paddpg" seeds="1 2 3 4 5" jobs=1
max_runs=0 episodes="" results=docs/results/table1/results.jsonl work=runs/table1
while (($#)); do
  case $1 in
    --domains) domains=$2; shift 2 ;;
    --algorithms) algorithms=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --max_runs) max_runs=$2; shift 2 ;;
    --episodes) episodes=$2; shift 2 ;;
    --results) results=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    -h|--help) sed -n 2,14p "$0"; exit 0 ;;
    *) echo "table1: unknown option $1 (--help)" >&2; exit 2 ;;
  esac
done
train=${MPDQN_BUILD_DIR:-build}/tools/train/mpdqn-train
[[ -x $train ]] || { echo "table1: $train missing: build first (tools/setup.sh)" >&2; exit 1; }
mkdir -p "$(dirname "$results")" "$work"
touch "$results"
commit=$(git describe --always --dirty 2>/dev/null || echo unknown)
machine="$(hostname), $(nproc) cores, $(awk -F': ' '/model name/ {print $2; exit}' /proc/cpuinfo)"

done_before() {  # domain algorithm seed episodes hash
  python3 - "$results" "$@" <<'PY'
import json, sys
path, domain, algorithm, seed, episodes, digest = sys.argv[1:7]
for line in open(path):
    line = line.strip()
    if not line:
        continue
    r = json.loads(line)
    if (r["domain"], r["algorithm"], str(r["seed"]), str(r["episodes"]), r["preset_sha256"]) == \
            (domain, algorithm, seed, episodes, digest):
        sys.exit(0)
sys.exit(1)
PY
}

run_one() {  # domain algorithm seed
  local domain=$1 algorithm=$2 seed=$3
  local preset=deploy/configs/${domain}_${algorithm}.conf name=${1}_${2}_seed${3}
  local digest n start
  digest=$(sha256sum "$preset" | cut -d' ' -f1)
  n=${episodes:-$(sed -n 's/^episodes *= *\([0-9]*\).*/\1/p' "$preset")}
  rm -f "$work/$name.jsonl"
  start=$(date +%s)
  "$train" --config "$preset" --seed "$seed" --episodes "$n" --metrics "$work/$name.jsonl" \
    --progress_every_s 300 >"$work/$name.out" 2>"$work/$name.log" || {
    echo "[table1] $name FAILED (log $work/$name.log)" >&2; return 1; }
  local wall=$(( $(date +%s) - start ))
  python3 - "$work/$name.jsonl" "$results" "$domain" "$algorithm" "$seed" "$n" "$preset" "$digest" \
      "$commit" "$wall" "$machine" <<'PY'
import fcntl, json, sys, time
metrics, results, domain, algorithm, seed, n, preset, digest, commit, wall, machine = sys.argv[1:12]
final = [json.loads(l) for l in open(metrics) if '"final_eval"' in l][-1]
line = {"domain": domain, "algorithm": algorithm, "seed": int(seed), "episodes": int(n),
        "preset": preset, "preset_sha256": digest, "commit": commit,
        "greedy_return_mean": final["mean_return"], "greedy_return_std": final["std_return"],
        "p_goal": final["p_goal"], "steps_to_goal": final["mean_steps_to_goal"],
        "steps_to_goal_per_episode": final["steps_to_goal_per_episode"],
        "eval_episodes": final["eval_episodes"], "updates": final["updates"],
        "wall_s": int(wall), "machine": machine, "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
with open(results, "a") as f:
    fcntl.flock(f, fcntl.LOCK_EX)
    f.write(json.dumps(line) + "\n")
print(f"[table1] {domain} {algorithm} seed {seed}: greedy {line['greedy_return_mean']:.4f} "
      f"P(goal) {line['p_goal']:.3f} ({wall} s)")
PY
}

todo=()
for domain in $domains; do
  for algorithm in $algorithms; do
    preset=deploy/configs/${domain}_${algorithm}.conf
    [[ -f $preset ]] || { echo "table1: no preset $preset" >&2; exit 2; }
    digest=$(sha256sum "$preset" | cut -d' ' -f1)
    n=${episodes:-$(sed -n 's/^episodes *= *\([0-9]*\).*/\1/p' "$preset")}
    for seed in $seeds; do
      if done_before "$domain" "$algorithm" "$seed" "$n" "$digest"; then
        echo "[table1] $domain $algorithm seed $seed ($n episodes): done before, skipped"
      else
        todo+=("$domain $algorithm $seed")
      fi
    done
  done
done
((max_runs > 0 && ${#todo[@]} > max_runs)) && todo=("${todo[@]:0:max_runs}")
echo "[table1] ${#todo[@]} runs to do, $jobs at a time; results in $results"
running=0 failed=0
for t in "${todo[@]}"; do
  # shellcheck disable=SC2086
  run_one $t &
  running=$((running + 1))
  if ((running >= jobs)); then wait -n || failed=$((failed + 1)); running=$((running - 1)); fi
done
while ((running > 0)); do wait -n || failed=$((failed + 1)); running=$((running - 1)); done
((failed == 0)) || { echo "[table1] $failed runs failed" >&2; exit 1; }
echo "[table1] done"
