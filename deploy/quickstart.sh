#!/usr/bin/env bash
# The main job: a local training cluster (an env server, two actors, an evaluation actor and the
# learner, on free loopback ports) trains MP-DQN on Platform with the paper preset until the
# evaluation actor's last 100 greedy episodes average at least --target (0.95; progress every
# 10 s; --episodes caps the training, 30 000 by default). Then training pauses and a greedy
# evaluation actor plays 1000 episodes with the policy (no exploration): if they average at
# least the target too, the run is done; if not, training resumes until the evaluation actor
# has played 100 more episodes at the target, and the 1000-episode check is made again. The
# time to target and the final figures are printed, and the learning curve is drawn
# (learning_curve.png in the run directory, with python3-matplotlib). Everything stops cleanly
# at the end (or on Ctrl-C); exit status 3 when the cap came first.
#   deploy/quickstart.sh [--target R | --no_target] [--episodes N] [--config FILE] [--seed S]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${MPDQN_BUILD_DIR:-build}
episodes=30000 config=deploy/configs/platform_mpdqn.conf target=0.95 seed=""
while (($#)); do
  case $1 in
    --episodes) episodes=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    --target) target=$2; shift 2 ;;
    --no_target) target=""; shift ;;
    --seed) seed=$2; shift 2 ;;
    -h|--help) sed -n 2,9p "$0"; exit 0 ;;
    *) echo "quickstart: unknown option $1 (--help)" >&2; exit 2 ;;
  esac
done
for bin in env_server/mpdqn-env-server learner/service/mpdqn-learner actor/mpdqn-actor tools/ctl/mpdqnctl; do
  [[ -x $build/$bin ]] || { echo "quickstart: $build/$bin not built; run tools/setup.sh first" >&2; exit 1; }
done
run_dir=${MPDQN_RUN_DIR:-runs/quickstart-$(date +%Y%m%d-%H%M%S)}
trap 'deploy/local_cluster.sh down --run_dir "$run_dir" >/dev/null 2>&1 || true' EXIT
set_args=()
[[ -n $seed ]] && set_args=(--set "seed=$seed")
deploy/local_cluster.sh up --config "$config" --run_dir "$run_dir" --actors 2 --num_envs 8 "${set_args[@]}"
start=$SECONDS
status=0 train_s=0 checks=0 checks_s=0
learner="127.0.0.1:$(cat "$run_dir/learner.port")"
eval_count() { "$build/tools/ctl/mpdqnctl" status --json --target "$learner" | sed -n 's/.*"evalEpisodes": "\{0,1\}\([0-9]*\).*/\1/p' | head -1; }
if [[ -n $target ]]; then
  echo "[quickstart] training until the greedy return over the evaluation actor's last 100 episodes is >= $target (at most $episodes episodes)"
  min_eval=100
  while true; do
    status=0
    deploy/local_cluster.sh wait --run_dir "$run_dir" --episodes "$episodes" --target_eval_return "$target" \
      --min_eval_episodes "$min_eval" --poll_s 5 || status=$?
    ((status == 0 || status == 3)) || exit "$status"
    deploy/local_cluster.sh pause --run_dir "$run_dir"  # the policy is fixed from here
    train_s=$((SECONDS - start - checks_s)) check_start=$SECONDS
    final=$(deploy/local_cluster.sh eval --run_dir "$run_dir" --config "$config" --episodes 1000)
    checks=$((checks + 1)) checks_s=$((checks_s + SECONDS - check_start))
    mean=$(sed -n 's/.*"mean_return":\([0-9.e+-]*\).*/\1/p' <<<"$final")
    echo "[quickstart] check $checks: 1000 greedy episodes (no exploration) with the paused policy: mean return $mean"
    if ((status == 3)) || awk -v r="$mean" -v t="$target" 'BEGIN { exit !(r >= t) }'; then break; fi
    echo "[quickstart] below $target: training on"
    min_eval=$(( $(eval_count) + 100 ))
    deploy/local_cluster.sh resume --run_dir "$run_dir"
  done
else
  deploy/local_cluster.sh wait --run_dir "$run_dir" --episodes "$episodes"
  deploy/local_cluster.sh pause --run_dir "$run_dir"
  train_s=$((SECONDS - start))
  final=$(deploy/local_cluster.sh eval --run_dir "$run_dir" --config "$config" --episodes 1000)
fi
"$build/tools/ctl/mpdqnctl" status --target "$learner" || true  # the learner (the actors are paused)
echo "[quickstart] final greedy evaluation (1000 episodes, no exploration): $final"
if [[ -n $target ]]; then
  if ((status == 0)); then
    echo "[quickstart] time to target $target: ${train_s} s of training from the cluster's start ($checks 1000-episode check(s), ${checks_s} s, not counted)"
    echo "{\"kind\":\"quickstart\",\"target\":$target,\"reached\":true,\"train_s\":$train_s,\"checks\":$checks,\"final\":$final}" >"$run_dir/quickstart.json"
  else
    echo "[quickstart] target $target not reached within $episodes episodes (${train_s} s)"
    echo "{\"kind\":\"quickstart\",\"target\":$target,\"reached\":false,\"train_s\":$train_s,\"checks\":$checks,\"final\":$final}" >"$run_dir/quickstart.json"
  fi
fi
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 tools/plot_curves.py --learner "$run_dir/learner_metrics.jsonl" \
    --out "$run_dir/learning_curve.png" --title "quickstart: MP-DQN on Platform (cluster)" \
    ${target:+--target "$target"} && echo "[quickstart] learning curve: $run_dir/learning_curve.png"
else
  echo "[quickstart] no python3-matplotlib: no learning-curve plot (apt-get install python3-matplotlib)"
fi
echo "[quickstart] run directory: $run_dir (logs/, checkpoints/, learner_metrics.jsonl)"
exit "$status"
