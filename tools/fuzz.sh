#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang with ASan + UBSan, build-fuzz/) and runs each
# for the given seconds from its kept corpus (tests/fuzz/corpus/<target>, committed; new inputs
# go to runs/fuzz/<target>/ first). Then the corpus grows, as OSS-Fuzz keeps its corpora: the
# new inputs that reach code the kept ones do not are merged into tests/fuzz/corpus/<target>
# (-merge=1), to be committed. Fails on any crash, leak, timeout or sanitizer report; the input
# that caused it is kept as runs/fuzz/<target>-crash-* (or -leak-, -timeout-).
#   tools/fuzz.sh [seconds per target (default 60)] [target ...]
# Needs Debian's clang and libfuzzer-14-dev (installed here when running as root).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${1:-60}
(($#)) && shift
targets=("$@")
((${#targets[@]})) || targets=(fuzz_env_session fuzz_episode_validation fuzz_learner_submit fuzz_config fuzz_domain_steps fuzz_hfo_rounding fuzz_learner_storage fuzz_actor_decoders)

if ! command -v clang++ >/dev/null || ! dpkg-query -W -f='${Status}' libfuzzer-14-dev 2>/dev/null | grep -q "install ok installed"; then
  if [[ $(id -u) -eq 0 ]]; then
    echo "[fuzz] installing clang and libfuzzer-14-dev"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang libfuzzer-14-dev >/dev/null
  else
    echo "[fuzz] error: needs clang and libfuzzer-14-dev (apt-get install clang libfuzzer-14-dev)" >&2
    exit 1
  fi
fi
build=${MPDQN_FUZZ_BUILD_DIR:-build-fuzz}
generator=()
[[ -f $build/CMakeCache.txt ]] || { command -v ninja >/dev/null && generator=(-G Ninja); }
CC=clang CXX=clang++ cmake -S . -B "$build" "${generator[@]}" -DMPDQN_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
echo "[fuzz] building ${targets[*]}"
cmake --build "$build" -j "${MPDQN_JOBS:-$(nproc)}" --target "${targets[@]}"
mkdir -p runs/fuzz
failed=()
for t in "${targets[@]}"; do
  work=runs/fuzz/$t
  mkdir -p "$work"
  echo "[fuzz] $t: ${seconds} s"
  if "$build/tests/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="runs/fuzz/$t-" "$work" "tests/fuzz/corpus/$t" \
       >"runs/fuzz/$t.log" 2>&1; then
    mkdir -p "tests/fuzz/corpus/$t"
    before=$(ls "tests/fuzz/corpus/$t" | wc -l)
    "$build/tests/fuzz/$t" -merge=1 -timeout=10 -rss_limit_mb=2048 "tests/fuzz/corpus/$t" "$work" \
      >>"runs/fuzz/$t.log" 2>&1 || echo "[fuzz] $t: merge failed (see runs/fuzz/$t.log)" >&2
    echo "[fuzz] $t: clean ($(grep -o 'stat::number_of_executed_units: *[0-9]*' "runs/fuzz/$t.log" | head -1 | grep -o '[0-9]*$') inputs); corpus $before -> $(ls "tests/fuzz/corpus/$t" | wc -l) files"
  else
    echo "[fuzz] $t: FAILED (log runs/fuzz/$t.log):" >&2
    grep -E "ERROR|SUMMARY|runtime error|Test unit written" "runs/fuzz/$t.log" | head -10 >&2 || true
    failed+=("$t")
  fi
done
if ((${#failed[@]})); then
  echo "[fuzz] ${#failed[@]} of ${#targets[@]} failed: ${failed[*]}" >&2
  exit 1
fi
echo "[fuzz] all ${#targets[@]} targets clean"
