#!/usr/bin/env bash
# The main job, end to end on this machine: start an mpdqn-env-server on a free loopback port,
# check it with a short random-policy rollout of Platform, stop it, then train MP-DQN on
# Platform with the paper preset (3000 episodes, one process) and print the final greedy
# evaluation. (Becomes the local training cluster once the distributed runtime lands.)
#   deploy/quickstart.sh [extra mpdqn-train flags, e.g. --episodes 5000 --seed 2]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir=${MPDQN_BUILD_DIR:-build}
server=$build_dir/env_server/mpdqn-env-server
rollout=$build_dir/tools/rollout/mpdqn-rollout
train=$build_dir/tools/train/mpdqn-train
for bin in "$server" "$rollout" "$train"; do
  [[ -x $bin ]] || { echo "quickstart: $bin not built; run tools/setup.sh first" >&2; exit 1; }
done

run_dir=${MPDQN_RUN_DIR:-runs/quickstart-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$run_dir"
"$server" --port=0 --port_file="$run_dir/env.port" >"$run_dir/env-server.log" 2>&1 &
server_pid=$!
trap 'kill -TERM $server_pid 2>/dev/null; wait $server_pid 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  [[ -s "$run_dir/env.port" ]] && break
  kill -0 $server_pid 2>/dev/null || { cat "$run_dir/env-server.log" >&2; exit 1; }
  sleep 0.1
done
port=$(cat "$run_dir/env.port")
echo "[quickstart] env server on 127.0.0.1:$port (log: $run_dir/env-server.log)"
"$rollout" --target="127.0.0.1:$port" --domain=platform --episodes=1000 --num_envs=16
kill -TERM $server_pid && wait $server_pid 2>/dev/null || true
trap - EXIT

echo "[quickstart] training MP-DQN on Platform (paper preset, 3000 episodes)"
"$train" --config deploy/configs/platform_mpdqn.conf --episodes 3000 \
  --metrics "$run_dir/metrics.jsonl" --save "$run_dir/agent.pt" "$@" 2> >(tee "$run_dir/train.log" >&2)
echo "[quickstart] metrics: $run_dir/metrics.jsonl, checkpoint: $run_dir/agent.pt"
