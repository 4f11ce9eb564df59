#!/usr/bin/env bash
# The main job: a local training cluster (an env server, two actors, an evaluation actor and the
# learner, on free loopback ports) trains MP-DQN on Platform with the paper preset until the
# learner has received --episodes training episodes (progress every 10 s), then a greedy
# evaluation actor plays 1000 episodes with the final policy (no exploration) and the result
# is printed. Everything stops cleanly at the end (or on Ctrl-C).
#   deploy/quickstart.sh [--episodes N] [--config FILE]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${MPDQN_BUILD_DIR:-build}
episodes=4000 config=deploy/configs/platform_mpdqn.conf
while (($#)); do
  case $1 in
    --episodes) episodes=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    *) echo "quickstart: unknown option $1" >&2; exit 2 ;;
  esac
done
for bin in env_server/mpdqn-env-server learner/service/mpdqn-learner actor/mpdqn-actor tools/ctl/mpdqnctl; do
  [[ -x $build/$bin ]] || { echo "quickstart: $build/$bin not built; run tools/setup.sh first" >&2; exit 1; }
done
run_dir=${MPDQN_RUN_DIR:-runs/quickstart-$(date +%Y%m%d-%H%M%S)}
trap 'deploy/local_cluster.sh down --run_dir "$run_dir" >/dev/null 2>&1 || true' EXIT
deploy/local_cluster.sh up --config "$config" --run_dir "$run_dir" --actors 2 --num_envs 8
learner="127.0.0.1:$(cat "$run_dir/learner.port")"
field() { sed -n "s/.*\"$1\": \"\{0,1\}\([0-9.e+-]*\).*/\1/p" | head -1; }
start=$SECONDS
while true; do
  sleep 10
  json=$("$build/tools/ctl/mpdqnctl" status --json --target "$learner")
  got=$(field episodesReceived <<<"$json")
  printf '[quickstart] %4ds  episodes %s/%s  updates %s  training return(100) %s  eval return(100) %s  P(goal) %s\n' \
    $((SECONDS - start)) "${got:-0}" "$episodes" "$(field updates <<<"$json")" \
    "$(field recentReturn <<<"$json")" "$(field evalReturn <<<"$json")" "$(field evalPGoal <<<"$json")"
  [[ -n $got ]] && ((got >= episodes)) && break
done
"$build/tools/ctl/mpdqnctl" status --target "$learner"
echo "[quickstart] final greedy evaluation: 1000 episodes, no exploration"
"$build/actor/mpdqn-actor" --config "$config" --learner "$learner" \
  --env_servers "127.0.0.1:$(cat "$run_dir/env1.port")" --num_envs 50 --seed 777 --eval \
  --actor_id final-eval --max_episodes 1000 --eval_round 1000 --eval_pause_s 0 \
  --summary_file "$run_dir/final_eval.json" >"$run_dir/logs/final-eval.log" 2>&1
echo "[quickstart] $(cat "$run_dir/final_eval.json")"
echo "[quickstart] run directory: $run_dir (logs/, checkpoints/, learner_metrics.jsonl)"
