#!/usr/bin/env bash
# tools/experiments/cluster_curve.sh, short: one seed, 2 actors x 2 environments, 60 episodes in
# pieces, a policy every 7 updates, a 50-episode greedy evaluation: one result line with the counts
# the learner reports, the learner's metrics written, and every process it started gone afterwards.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
dir=$(mktemp -d /tmp/mpdqn-cluster-curve-test.XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$repo/tools/experiments/cluster_curve.sh" --seeds 3 --episodes 60 --actors 2 --num_envs 2 \
  --publish_every 7 --eval-episodes 50 --set initial_memory_threshold=32,batch_size=16 --out "$dir/out" >"$dir/log" 2>&1 || { cat "$dir/log"; exit 1; }
python3 - "$dir/out/results.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 1, rows
r = rows[0]
assert r["seed"] == 3 and r["piece_steps"] == 1 and r["actors"] == 2 and r["publish_every"] == 7, r
assert r["episodes"] == 60, f"the learner counted {r['episodes']} episodes, want 60"
assert 0.0 <= r["greedy_return"] <= 1.0 and r["updates"] > 0, r
assert 0.0 <= r["p_goal"] <= 1.0 and r["steps_to_goal"] >= 0 and r["steps_to_goal_per_episode"] >= 0, r
assert abs(r["steps_to_goal_per_episode"] - r["p_goal"] * r["steps_to_goal"]) < 1e-3 * max(1.0, r["steps_to_goal"]), r
print("cluster_curve_script: ok", r)
PY
[[ -s $dir/out/3.learner_metrics.jsonl ]] || { echo "FAIL: no learner metrics"; exit 1; }
for key in mean_return p_goal mean_steps_to_goal steps_to_goal_per_episode; do
  grep -q "\"$key\"" "$dir/out/3.eval.json" || { echo "FAIL: $key missing from the evaluation summary"; exit 1; }
done
if pgrep -f "$dir/out" >/dev/null; then echo "FAIL: processes left running"; pgrep -af "$dir/out"; exit 1; fi
echo "cluster_curve_script: passed"
