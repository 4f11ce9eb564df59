#!/usr/bin/env bash
# The sanitizer lane: the torch-free code (common/, env_server/) and its unit, golden-parity and
# service tests (common_test, the domain parity and conformance tests, env_server_test with a
# real mpdqn-env-server) built with ASan + UBSan (-fno-sanitize-recover: any report fails) in
# build-asan/, then run. LibTorch is left out: Debian's is not instrumented and its code is
# exercised by the main suite. Memory leaks are reported too (LeakSanitizer).
# --tsan: the same lane with ThreadSanitizer instead (build-tsan/; not run by CI: see README).
#   tools/sanitize.sh [--tsan] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sanitizer=address name="ASan + UBSan"
if [[ ${1:-} == --tsan ]]; then
  sanitizer=thread name=TSan
  shift
fi
build=${1:-$([[ $sanitizer == thread ]] && echo build-tsan || echo build-asan)}
generator=()
[[ -f $build/CMakeCache.txt ]] || { command -v ninja >/dev/null && generator=(-G Ninja); }
cmake -S . -B "$build" "${generator[@]}" -DMPDQN_ASAN_LANE=ON -DMPDQN_LANE_SANITIZER=$sanitizer \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
echo "[sanitize] building the torch-free code and its tests with $name in $build"
start=$(date +%s)
cmake --build "$build" -j "${MPDQN_JOBS:-$(nproc)}"
echo "[sanitize] built in $(( $(date +%s) - start )) s; running the tests"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
(cd "$build" && ctest --output-on-failure -j "${MPDQN_JOBS:-$(nproc)}" --timeout 900)
echo "[sanitize] clean"
