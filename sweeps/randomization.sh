#!/usr/bin/env bash
# The hold preset trained with domain randomization (env=randomized) over three seeds, two jobs
# at a time (~15 min a job here), then the robustness suite beside the shipped nominal yaw_hold
# seeds and the baseline (sweeps/robustness_figures.sh):
#   bash sweeps/randomization.sh [DIR]
set -euo pipefail
root=${1:-multirun/randomization}; shift $(( $# > 0 ? 1 : 0 ))
fishrl-train -m experiment=ablations/yaw_hold env=randomized name=yaw_hold_randomized seed=0,1,2 hydra/launcher=joblib \
  hydra.launcher.n_jobs=2 progress_bar=false hydra.sweep.dir="$root/train" "$@"
runs=()
for job in "$root"/train/*/; do  # labelled yaw_hold_randomized_seed<N>, so the seeds pool
  seed=$(python -c "import json, sys; print(json.load(open(sys.argv[1]))['seed'])" "$job/card.json")
  ln -sfn "$(cd "$job" && pwd)" "$root/yaw_hold_randomized_seed$seed"; runs+=("$root/yaw_hold_randomized_seed$seed")
done
bash "$(dirname "$0")/robustness_figures.sh" "$root/figures" docs/runs/yaw_hold_seed? "${runs[@]}"
