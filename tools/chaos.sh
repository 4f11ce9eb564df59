#!/usr/bin/env bash
# Runs the chaos test (tests/cluster/chaos_test.cc) for longer than CI does: kills, stops and
# restarts of actors, env servers and the learner at random while a cluster trains, then exact
# accounting (every acknowledged episode stored once) and a greedy evaluation.
#   tools/chaos.sh [minutes (default 10)] [seed (default 1)] [--build build]
# The output (kills per kind, episodes acknowledged / stored / lost) is also written to
# runs/chaos/chaos-<date>-seed<seed>.log.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
minutes=${1:-10} seed=${2:-1} build=build
[[ ${3:-} == --build ]] && build=${4:?--build needs a directory}
[[ $minutes =~ ^[0-9]+$ && $seed =~ ^[0-9]+$ ]] || { echo "usage: tools/chaos.sh [minutes] [seed] [--build DIR]" >&2; exit 2; }
[[ -x $build/tests/cluster/chaos_test ]] || cmake --build "$build" --target chaos_test
mkdir -p runs/chaos
log=runs/chaos/chaos-$(date +%Y%m%d-%H%M%S)-seed$seed.log
echo "[chaos] ${minutes} min, seed $seed; log $log"
MPDQN_CHAOS_SECONDS=$((minutes * 60)) MPDQN_CHAOS_SEED=$seed \
  timeout $((minutes * 60 + 1200)) "$build/tests/cluster/chaos_test" 2>&1 | tee "$log"
exit "${PIPESTATUS[0]}"
