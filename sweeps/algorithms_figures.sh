#!/usr/bin/env bash
# The DDPG / TD3 / SAC comparison from training runs (no training): each run's policy_best.pt on
# the yaw grid and the yaw manoeuvre, labelled <algorithm>_seed<N> so fishrl-figures pools the
# seeds of each algorithm (mean +- 95 % CI in paper_comparison.md, bands in Figs 8-9), the
# classical baseline beside them, and the validation curves against wall time.
#   bash sweeps/algorithms_figures.sh OUT_DIR RUN_DIR...
#   bash sweeps/algorithms_figures.sh docs/figures/algorithms docs/runs/yaw_hold_seed? docs/runs/algorithms/*/
set -euo pipefail
out=$1; shift
root=outputs/algorithms_eval
rm -rf "$root"
for run in "$@"; do
  label=$(python -c "import json, sys; c = json.load(open(sys.argv[1]))
print(f\"{c.get('algorithm', 'ddpg')}_seed{c['seed']}\")" "$run/card.json")
  fishrl-eval -m "policy=\"$run/checkpoints/policy_best.pt\"" label="$label" eval=yaw_grid,yaw_manoeuvre \
    hydra.sweep.dir="$root/$label" hydra/job_logging=disabled
done
fishrl-eval -m policy=baseline eval=yaw_grid,yaw_manoeuvre hydra.sweep.dir="$root/baseline" hydra/job_logging=disabled
results=$(find "$root" -name eval_meta.json -exec dirname {} \; | sort | paste -sd, -)
runs=$(printf '%s\n' "$@" | sed 's:/*$::' | paste -sd, -)
fishrl-figures "results=[$results]" "runs=[$runs]" out="$out"
