#!/usr/bin/env bash
# Fig 10 for path following: the waypoint and line suites for training runs (policy_best.pt; the
# paper's way: only theta* changes) beside the classical baseline with full-amplitude strokes,
# then fig10a/fig10b and paper_comparison.md in OUT_DIR (labels: the run folders' names). No training.
#   bash sweeps/path_figures.sh OUT_DIR RUN_DIR...
#   bash sweeps/path_figures.sh docs/figures/paths docs/runs/yaw_hold_seed0 docs/runs/paths/*/
set -euo pipefail
out=$1; shift
root=outputs/path_eval
rm -rf "$root"
for run in "$@"; do
  label=$(basename "$run")   # a sweep's job folder: <experiment>_seed<N> from its card, so seeds pool
  [[ $label == *_seed[0-9]* ]] || label=$(python -c "import json, sys; c = json.load(open(sys.argv[1]))
print(f\"{c['experiment']}_seed{c['seed']}\")" "$run/card.json")
  fishrl-eval -m "policy=\"$run/checkpoints/policy_best.pt\"" label="$label" eval=waypoints,line \
    hydra.sweep.dir="$root/$label" hydra/job_logging=disabled
done
fishrl-eval -m policy=baseline controller=stroke_fast eval=waypoints,line hydra.sweep.dir="$root/baseline" \
  hydra/job_logging=disabled
fishrl-figures "results=[$(find "$root" -name eval_meta.json -exec dirname {} \; | sort | paste -sd, -)]" out="$out"
