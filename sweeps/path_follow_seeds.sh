#!/usr/bin/env bash
# The path-following preset over seeds, two jobs at a time, then Fig 10 for them beside the
# paper's way (the hold policy) and the full-stroke baseline (sweeps/path_figures.sh):
#   bash sweeps/path_follow_seeds.sh [SWEEP_DIR] [SEEDS=0,1,2]
set -euo pipefail
dir=${1:-multirun/path_follow_seeds}; seeds=${2:-0,1,2}
fishrl-train -m experiment=path_follow seed="$seeds" hydra/launcher=joblib hydra.launcher.n_jobs=2 \
  progress_bar=false hydra.sweep.dir="$dir"
bash "$(dirname "$0")/path_figures.sh" "$dir/figures" docs/runs/yaw_hold_seed0 "$dir"/*_*/
