#!/usr/bin/env bash
# The reference-compatibility ablations of algorithms.md §11 on Platform and Goal MP-DQN:
# each quirk option on against off (the other setting is the preset's, i.e. Table 1's own run
# of the same seed), seeds 1–3, the paper's budgets, through tools/experiments/table1.sh
# (--set/--tag; resumable, lines in the same results file, tagged).
#   tools/experiments/ablations.sh [--seeds "1 2 3"] [--domains "platform goal"] [--jobs 1]
#        [other table1.sh options, e.g. --episodes N for a smoke run]
# Then: /usr/bin/python3 tools/experiments/table1_summary.py   (prints the ablation table too)
#   §11.1 inverting gradients always on ............. inverting_gradients=false (quirk off)
#   §11.3 OU noise never reset ........................ compat_ou_never_reset=true (on)
#   §11.4 random actions keep the actor's parameters .. param_noise=uniform (off)
#   §11.5 time-limit ends stored as terminal .......... compat_truncation_as_terminal=true (on)
# §11.2 (PA-DDPG only) and §11.9 (n-step driver; these presets have β = 0) do not apply to
# them; §11.6–8 and §11.10 have no effect on learning.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
seeds="1 2 3" domains="platform goal" rest=()
while (($#)); do
  case $1 in
    --seeds) seeds=$2; shift 2 ;;
    --domains) domains=$2; shift 2 ;;
    -h|--help) sed -n 2,16p "$0"; exit 0 ;;
    *) rest+=("$1"); shift ;;
  esac
done
for ablation in "inverting_gradients=false no_inverting_gradients" \
                "compat_ou_never_reset=true ou_never_reset" \
                "param_noise=uniform uniform_random_params" \
                "compat_truncation_as_terminal=true truncation_as_terminal"; do
  read -r set tag <<<"$ablation"
  echo "[ablations] $tag ($set)"
  tools/experiments/table1.sh --domains "$domains" --algorithms mpdqn --seeds "$seeds" \
    --set "$set" --tag "$tag" "${rest[@]}"
done
