#!/usr/bin/env bash
# mpdqn-sensitivity (Figure 2): on short-trained Platform agents, MP-DQN's and SP-DQN's Q_k do
# not move at all when another action j's parameter is swept and the best of the k ≠ j never
# changes (by construction); P-DQN's do move. The figure's sweep is written.
set -euo pipefail
build=${MPDQN_BUILD_DIR:-build}
dir=$(mktemp -d /tmp/mpdqn-sensitivity-test.XXXXXX)
trap 'rm -rf "$dir"' EXIT
for a in pdqn mpdqn spdqn; do
  "$build/tools/train/mpdqn-train" --config "deploy/configs/platform_$a.conf" --episodes 300 \
    --set eval_episodes=0 --save "$dir/$a.pt" --progress_every_s 1000 >/dev/null 2>&1
  "$build/tools/sensitivity/mpdqn-sensitivity" --config "deploy/configs/platform_$a.conf" \
    --load "$dir/$a.pt" --episodes 5 --grid 21 --label "$a" --out "$dir/$a.json" >"$dir/$a.out"
done
if "$build/tools/sensitivity/mpdqn-sensitivity" --config deploy/configs/platform_pdqn.conf \
    --load "$dir/pdqn.pt" --out "$dir/x.json" --sweep_param 9 >/dev/null 2>&1; then
  echo "FAIL: an out-of-range --sweep_param was accepted"; exit 1
fi
python3 - "$dir" <<'PY'
import json, os, sys
d = sys.argv[1]
r = {a: json.load(open(os.path.join(d, a + ".json"))) for a in ("pdqn", "mpdqn", "spdqn")}
for a in ("mpdqn", "spdqn"):
    assert r[a]["pairs"] > 0 and r[a]["flipped_pairs"] == 0, r[a]
    assert r[a]["max_q_shift"] == 0.0, (a, r[a]["max_q_shift"])
assert r["pdqn"]["max_q_shift"] > 0.0, r["pdqn"]
for a, v in r.items():
    f = v.get("figure")
    if f:
        assert len(f["values"]) == 21 and len(f["q"]) == 3 and all(len(q) == 21 for q in f["q"]), a
print("sensitivity_test: ok", {a: (v["flipped_pairs"], v["pairs"], round(v["max_q_shift"], 6)) for a, v in r.items()})
PY
