#!/usr/bin/env bash
# The main job, end to end on this machine: start an mpdqn-env-server on a free loopback port,
# run a random-policy rollout of Platform against it (progress on stderr), stop the server.
# (Becomes the local training cluster once the learner lands.)
#   deploy/quickstart.sh [--episodes N] [--num_envs N] [--domain platform|goal]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir=${MPDQN_BUILD_DIR:-build}
for bin in mpdqn-env-server mpdqn-rollout; do
  if ! find "$build_dir" -name "$bin" -type f -perm -u+x | grep -q .; then
    echo "quickstart: $bin not built; run tools/setup.sh first" >&2
    exit 1
  fi
done
server=$(find "$build_dir" -name mpdqn-env-server -type f | head -1)
rollout=$(find "$build_dir" -name mpdqn-rollout -type f | head -1)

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
"$rollout" --target="127.0.0.1:$port" --domain=platform --episodes=2000 --num_envs=16 "$@"
