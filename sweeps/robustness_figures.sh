#!/usr/bin/env bash
# The robustness suite (fishrl-eval eval=robustness: the yaw grid on fish scaled x0.5..x2) for
# training runs and the classical baseline, then robustness.md and robustness.png with the seeds
# of each configuration pooled (labels: the run folders' names; *_seed<N> pool). No training.
#   bash sweeps/robustness_figures.sh OUT_DIR RUN_DIR...
#   bash sweeps/robustness_figures.sh docs/figures/robustness docs/runs/yaw_hold_seed? docs/runs/randomized/*/
set -euo pipefail
out=$1; shift
root=outputs/robustness_eval
rm -rf "$root"
for run in "$@"; do
  label=$(basename "$run")
  fishrl-eval "policy=\"$run/checkpoints/policy_best.pt\"" label="$label" eval=robustness \
    hydra.run.dir="$root/$label" hydra/job_logging=disabled
done
fishrl-eval policy=baseline eval=robustness hydra.run.dir="$root/baseline" hydra/job_logging=disabled
fishrl-figures "results=[$(find "$root" -name eval_meta.json -exec dirname {} \; | sort | paste -sd, -)]" out="$out"
