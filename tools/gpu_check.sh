#!/usr/bin/env bash
# The GPU learner's device check, for a machine with an NVIDIA GPU and a CUDA LibTorch
# (README "Learner on a GPU"). Builds what it needs into build-gpu/ against that LibTorch, then:
#   1. mpdqn-bench-learner on cuda and on cpu in the same run (every algorithm × domain preset);
#   2. a short mpdqn-train on Platform MP-DQN with --device cuda, greedy evaluation at the end;
# and writes one results file (JSON lines). Without a GPU, or without a CUDA LibTorch, it says so
# and exits 77 (skipped) after writing that to the results file.
#   tools/gpu_check.sh [--out FILE] [--episodes N] [--bench-min-time S]
# Environment: MPDQN_TORCH_PREFIX (a LibTorch prefix; default: the one inside python3's torch),
#              MPDQN_BUILD_DIR (default build-gpu), MPDQN_JOBS.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=runs/gpu-check-$(date +%Y%m%d-%H%M%S).jsonl episodes=20000 bench_min_time=0.5
while (($#)); do
  case $1 in
    --out) out=$2; shift 2 ;;
    --episodes) episodes=$2; shift 2 ;;
    --bench-min-time) bench_min_time=$2; shift 2 ;;
    *) echo "gpu_check: unknown option $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$(dirname "$out")"
record() { echo "$1" >>"$out"; }
skip() {
  echo "gpu_check: skipped: $1"
  record "{\"kind\":\"gpu_check\",\"status\":\"skipped\",\"reason\":\"$1\",\"host\":\"$(hostname)\",\"commit\":\"$(git rev-parse --short HEAD 2>/dev/null || echo unknown)\"}"
  exit 77
}

# 1. A GPU.
if ! command -v nvidia-smi >/dev/null; then skip "no NVIDIA GPU: nvidia-smi not found"; fi
gpu=$(nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader 2>/dev/null | head -1 || true)
[[ -n $gpu ]] || skip "no NVIDIA GPU: nvidia-smi lists none"
echo "gpu_check: GPU: $gpu"

# 2. A CUDA LibTorch with the C++11 ABI (see CMakeLists.txt).
if [[ -z ${MPDQN_TORCH_PREFIX:-} ]]; then
  MPDQN_TORCH_PREFIX=$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)' 2>/dev/null) ||
    skip "no CUDA LibTorch: set MPDQN_TORCH_PREFIX or install a CUDA torch for python3"
  python3 -c 'import sys, torch; sys.exit(0 if torch.cuda.is_available() else 1)' ||
    skip "python3's torch $(python3 -c 'import torch; print(torch.__version__)') has no CUDA or sees no GPU"
  python3 -c 'import sys, torch; sys.exit(0 if torch.compiled_with_cxx11_abi() else 1)' ||
    skip "python3's torch was built with the pre-C++11 string ABI; Debian's gRPC needs the C++11 one"
fi
export MPDQN_TORCH_PREFIX
echo "gpu_check: LibTorch from $MPDQN_TORCH_PREFIX"

# 3. Build (Debian's gRPC, protobuf, abseil, spdlog, GoogleTest must be installed: tools/setup.sh
#    installs them where apt works).
build=${MPDQN_BUILD_DIR:-build-gpu}
start=$SECONDS
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DMPDQN_TORCH_PREFIX="$MPDQN_TORCH_PREFIX" >/dev/null
cmake --build "$build" -j "${MPDQN_JOBS:-$(nproc)}" --target mpdqn-bench-learner mpdqn-train agent_parity_test
record "{\"kind\":\"build\",\"seconds\":$((SECONDS - start)),\"gpu\":\"$gpu\",\"torch\":\"$MPDQN_TORCH_PREFIX\",\"commit\":\"$(git rev-parse --short HEAD 2>/dev/null || echo unknown)\"}"

# 4. Agent parity on the GPU.
parity=pass
MPDQN_TEST_DEVICE=cuda "$build/tests/learner/agent_parity_test" >"$out.parity.log" 2>&1 || parity=fail
worst=$(grep -o 'worst error / tolerance = [0-9.e+-]*' "$out.parity.log" | awk '{print $NF}' | sort -g | tail -1)
record "{\"kind\":\"parity\",\"device\":\"cuda\",\"result\":\"$parity\",\"worst_error_over_tolerance\":${worst:-null}}"
echo "gpu_check: agent parity on cuda: $parity (worst error/tolerance ${worst:-?}; log $out.parity.log)"

# 5. Updates per second on cuda and cpu, same run.
"$build/tools/bench/mpdqn-bench-learner" --benchmark_min_time="$bench_min_time" \
  --benchmark_format=json --benchmark_out="$out.bench.json" --benchmark_out_format=json >/dev/null
python3 - "$out.bench.json" >>"$out" <<'EOF'
import json, sys
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    ms = b["real_time"] / (1e6 if b["time_unit"] == "ns" else 1e3 if b["time_unit"] == "us" else 1)
    print(json.dumps({"kind": "bench", "name": b["name"], "ms_per_update": ms, "updates_per_s": 1e3 / ms}))
EOF
grep '"bench"' "$out" | python3 -c 'import json, sys
for line in sys.stdin:
    r = json.loads(line)
    print("gpu_check: %-40s %9.0f updates/s" % (r["name"], r["updates_per_s"]))'

# 6. Platform MP-DQN on the GPU.
"$build/tools/train/mpdqn-train" --config deploy/configs/platform_mpdqn.conf --device cuda \
  --episodes "$episodes" --metrics "$out.train.jsonl" --progress_every_s 30 | tee "$out.train.out"
final=$(grep '"final_eval"' "$out.train.jsonl" | tail -1)
record "{\"kind\":\"train\",\"device\":\"cuda\",\"episodes\":$episodes,\"final_eval\":$final}"
echo "gpu_check: results in $out"
