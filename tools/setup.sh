#!/usr/bin/env bash
# Sets up everything mpdqn needs on Debian 12 and builds it into build/.
#   tools/setup.sh            install missing packages (apt-get as root, else sudo), configure, build
# Idempotent: installed packages are skipped and the build is incremental (ccache when present).
# Environment: MPDQN_BUILD_DIR (default build), MPDQN_BUILD_TYPE (default Release),
#              MPDQN_JOBS (default: number of cores), MPDQN_TORCH_PREFIX (another LibTorch, e.g.
#              a CUDA one; "pip" = the one inside python3's torch; then libtorch-dev is not
#              installed — README "Learner on a GPU").
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

packages=(
  build-essential cmake ninja-build pkg-config ccache
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libtorch-dev libabsl-dev libspdlog-dev libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev
  libblas-dev           # BLAS headers and link library for the dense kernels
  libopenblas0-pthread  # optimised BLAS for LibTorch and the kernels (replaces the reference BLAS)
  openssl               # deploy/make_certs.sh and the TLS tests
  prometheus-cpp-dev    # the /metrics endpoints (--metrics_port)
  prometheus            # the metrics test scrapes them with a real Prometheus
  python3 python3-grpcio python3-protobuf python3-numpy python3-pytest  # python/ client and its tests
  python3-matplotlib    # tools/plot_curves.py (learning curves)
)

if [[ ${MPDQN_TORCH_PREFIX:-} == pip ]]; then
  MPDQN_TORCH_PREFIX=$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)') || {
    echo "[setup] error: MPDQN_TORCH_PREFIX=pip, but python3 cannot import torch" >&2; exit 1; }
fi
if [[ -n ${MPDQN_TORCH_PREFIX:-} ]]; then
  export MPDQN_TORCH_PREFIX
  echo "[setup] LibTorch from MPDQN_TORCH_PREFIX=$MPDQN_TORCH_PREFIX"
  packages=("${packages[@]/libtorch-dev}")
fi

missing=()
for p in "${packages[@]}"; do
  [[ -n $p ]] || continue
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "[setup] installing: ${missing[*]}"
  if [[ $(id -u) -eq 0 ]]; then
    apt_get=(apt-get)
  elif command -v sudo >/dev/null; then
    apt_get=(sudo apt-get)
  else
    echo "[setup] error: need root or sudo to install ${missing[*]}" >&2
    exit 1
  fi
  "${apt_get[@]}" update -qq
  DEBIAN_FRONTEND=noninteractive "${apt_get[@]}" install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "[setup] all Debian packages present"
fi

build_dir=${MPDQN_BUILD_DIR:-build}
jobs=${MPDQN_JOBS:-$(nproc)}
generator=()
if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  command -v ninja >/dev/null && generator=(-G Ninja)
fi
echo "[setup] configuring $build_dir"
torch_prefix=()
[[ -n ${MPDQN_TORCH_PREFIX:-} ]] && torch_prefix=(-DMPDQN_TORCH_PREFIX="$MPDQN_TORCH_PREFIX")
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE="${MPDQN_BUILD_TYPE:-Release}" \
  "${torch_prefix[@]}" >/dev/null
echo "[setup] building with $jobs jobs (first build takes a few minutes)"
start=$(date +%s)
cmake --build "$build_dir" -j "$jobs"
echo "[setup] build done in $(( $(date +%s) - start )) s: binaries in $build_dir/"
