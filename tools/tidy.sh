#!/usr/bin/env bash
# clang-tidy over the torch-free code (common/ without nets, env_server/, the torch-free wire
# layer) with the checks in .clang-tidy; any finding fails. Needs a configured build directory
# (compile_commands.json; tools/setup.sh makes one). Installs clang-tidy from Debian when run
# as root without it; elsewhere says that it skipped.
#   tools/tidy.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-${MPDQN_BUILD_DIR:-build}}
if ! command -v run-clang-tidy >/dev/null; then
  if [[ $(id -u) == 0 ]]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq clang-tidy >/dev/null
  else
    echo "tidy: clang-tidy is not installed (apt-get install clang-tidy); skipped" >&2
    exit 0
  fi
fi
[[ -f $build/compile_commands.json ]] || { echo "tidy: no $build/compile_commands.json (run tools/setup.sh)" >&2; exit 2; }
mapfile -t files < <(git ls-files 'common/*.cc' 'env_server/*.cc' | grep -v -e '^common/nets/' -e 'policy_wire')
echo "[tidy] ${#files[@]} files"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! run-clang-tidy -p "$build" -quiet -j "$(nproc)" "${files[@]}" >"$log" 2>&1 ||
   grep -q "error:" "$log"; then
  grep -A3 "error:" "$log" | head -100 >&2
  echo "[tidy] FAILED: $(grep -c "error:" "$log") findings" >&2
  exit 1
fi
echo "[tidy] clean"
