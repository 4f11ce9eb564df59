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
deploy/local_cluster.sh wait --run_dir "$run_dir" --episodes "$episodes"
deploy/local_cluster.sh status --run_dir "$run_dir"
echo "[quickstart] final greedy evaluation: 1000 episodes, no exploration"
echo "[quickstart] $(deploy/local_cluster.sh eval --run_dir "$run_dir" --config "$config" --episodes 1000)"
echo "[quickstart] run directory: $run_dir (logs/, checkpoints/, learner_metrics.jsonl)"
