#!/usr/bin/env bash
# tools/experiments/figure4.py on synthetic curve files: the PNG is written, ablation curves
# (tagged) are left out, and the learning-speed table and the MP-DQN vs P-DQN test hold the
# values worked by hand (first quarter = the first 2 of 8 blocks).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
py=/usr/bin/python3
"$py" -c "import numpy, matplotlib" 2>/dev/null ||
  { echo "figure4_test: needs python3-numpy and python3-matplotlib (tools/setup.sh installs them)"; exit 1; }
dir=$(mktemp -d /tmp/mpdqn-figure4-test.XXXXXX)
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/curves"
curve() {  # algorithm seed tag early late
  local name="platform_$1${3:+_$3}_seed$2"
  "$py" - "$dir/curves/$name.json" "$@" <<'PY'
import json, sys
path, algorithm, seed, tag, early, late = sys.argv[1:7]
train = [float(early)] * 2 + [float(late)] * 6
json.dump({"domain": "platform", "algorithm": algorithm, "seed": int(seed), "block": 100, "tag": tag,
           "train_return": train, "train_goal": [0.0] * 8, "evals": [[400, 0.5, 0.0], [800, 0.6, 0.1]]},
          open(path, "w"))
PY
}
curve mpdqn 1 "" 0.5 0.9
curve mpdqn 2 "" 0.7 0.9
curve pdqn 1 "" 0.1 0.5
curve pdqn 2 "" 0.3 0.7
curve mpdqn 1 ou 0.0 0.0  # an ablation: not drawn, not counted
"$py" "$repo/tools/experiments/figure4.py" "$dir/curves" --out "$dir/f.png" --domains platform >"$dir/out" 2>&1 ||
  { cat "$dir/out"; exit 1; }
cat "$dir/out"
[[ -s $dir/f.png ]] || { echo "FAIL: no PNG"; exit 1; }
# MP-DQN: first quarter 0.6 ± 0.141, whole (0.5·2 + 0.9·6)/8 = 0.8 and (0.7·2 + 0.9·6)/8 = 0.85.
grep -qF "| Platform | MP-DQN | 2 | 0.600 ± 0.141 | 0.825 ± 0.035 |" "$dir/out" || { echo "FAIL: MP-DQN row"; exit 1; }
# P-DQN: first quarter 0.2 ± 0.141, whole 0.4 and 0.6.
grep -qF "| Platform | P-DQN | 2 | 0.200 ± 0.141 | 0.500 ± 0.141 |" "$dir/out" || { echo "FAIL: P-DQN row"; exit 1; }
grep -qF "Platform, first quarter: MP-DQN − P-DQN = +0.400" "$dir/out" || { echo "FAIL: the test line"; exit 1; }
grep -qF "platform MP-DQN ×2, platform P-DQN ×2)" "$dir/out" || { echo "FAIL: the ablation curve was counted"; exit 1; }
echo "figure4_test: passed"
