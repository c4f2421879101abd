#!/usr/bin/env bash
# DDPG, TD3 and SAC on the hold preset (experiment=ablations/yaw_hold) over five seeds, two jobs at a time,
# then every policy_best.pt on the yaw grid and manoeuvre, pooled per algorithm in one table
# (paper_comparison.md) and figures (sweeps/algorithms_figures.sh):
#   bash sweeps/algorithms.sh [DIR]                 # ~12-15 min a job, 15 jobs: ~1.7 h on 2 cores
#   ALGOS=td3,sac bash sweeps/algorithms.sh [DIR]   # a subset (e.g. DDPG's seeds shipped already)
# Extra arguments after DIR go to fishrl-train (e.g. hydra/launcher=submitit_slurm).
set -euo pipefail
root=${1:-multirun/algorithms}; shift $(( $# > 0 ? 1 : 0 ))
fishrl-train -m experiment=ablations/yaw_hold "agent=${ALGOS:-ddpg,td3,sac}" seed=0,1,2,3,4 hydra/launcher=joblib \
  hydra.launcher.n_jobs=2 progress_bar=false hydra.sweep.dir="$root/train" "$@"
bash "$(dirname "$0")/algorithms_figures.sh" "$root/figures" "$root"/train/*/
echo "policies: $root/train/*/checkpoints/policy_best.pt; table and figures: $root/figures/"
