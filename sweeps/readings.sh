#!/usr/bin/env bash
# The readings of Eq 22 x the termination rule, one seed each (docs/reproduction.md, "Readings"):
# reward=paper | paper_text | no_alpha | hold  x  experiment=fast_yaw (early termination) | fast_yaw_hold
#   bash sweeps/readings.sh [SWEEP_DIR] [SEEDS=0]      (~12 min per pair of jobs on 2 cores)
set -euo pipefail
dir=${1:-multirun/readings}; seeds=${2:-0}
fishrl-train -m experiment=fast_yaw,ablations/fast_yaw_hold reward=paper,paper_text,no_alpha,hold seed="$seeds" \
  hydra/launcher=joblib hydra.launcher.n_jobs=2 progress_bar=false hydra.sweep.dir="$dir"
