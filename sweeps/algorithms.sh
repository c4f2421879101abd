#!/usr/bin/env bash
# DDPG, TD3 and SAC on the hold preset (experiment=yaw_hold) over five seeds, two jobs at a time,
# then the yaw grid of every policy_best.pt and one table (fishrl-report) and figure of the three:
#   bash sweeps/algorithms.sh [DIR]                 # ~12-15 min a job, 15 jobs: ~1.7 h on 2 cores
#   ALGOS=td3,sac bash sweeps/algorithms.sh [DIR]   # a subset (e.g. DDPG's seeds shipped already)
# Extra arguments after DIR go to fishrl-train (e.g. hydra/launcher=submitit_slurm).
set -euo pipefail
root=${1:-multirun/algorithms}; shift $(( $# > 0 ? 1 : 0 ))
fishrl-train -m experiment=yaw_hold "agent=${ALGOS:-ddpg,td3,sac}" seed=0,1,2,3,4 hydra/launcher=joblib \
  hydra.launcher.n_jobs=2 progress_bar=false hydra.sweep.dir="$root/train" "$@"
for job in "$root"/train/*/; do
  [ -f "$job/card.json" ] || continue
  label=$(python -c "import json, sys; c = json.load(open(sys.argv[1])); print(f\"{c['algorithm']}_seed{c['seed']}\")" \
    "$job/card.json")
  fishrl-eval "policy=\"${job}checkpoints/policy_best.pt\"" label="$label" eval=yaw_grid \
    hydra.run.dir="$root/eval/$label" hydra/job_logging=disabled
done
echo "policies: $root/train/*/checkpoints/policy_best.pt; yaw grids: $root/eval/"
