#!/usr/bin/env bash
# A hold preset over five seeds, two jobs at a time (~30 min per pair of seeds on a 2-core CPU):
#   bash sweeps/yaw_hold_seeds.sh [SWEEP_DIR] [EXPERIMENT=hold]
# then: for d in SWEEP_DIR/*/; do bash sweeps/ship_run.sh $d EXPERIMENT_seed$(jq .seed $d/card.json); done
set -euo pipefail
dir=${1:-multirun/yaw_hold_seeds}; experiment=${2:-hold}
fishrl-train -m experiment="$experiment" seed=0,1,2,3,4 hydra/launcher=joblib hydra.launcher.n_jobs=2 \
  progress_bar=false hydra.sweep.dir="$dir"
