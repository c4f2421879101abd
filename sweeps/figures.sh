#!/usr/bin/env bash
# make figures: Figs 7-10, paper_comparison.md and tables/ from every shipped run in docs/runs/
# (its validated policy_best.pt, else policy.pt) beside the classical baseline. No training; the
# tables come out byte for byte the same on every machine with the same torch build.
#   bash sweeps/figures.sh [OUT_DIR=docs/figures]
set -euo pipefail
out=${1:-docs/figures}
root=outputs/figures_eval
rm -rf "$root"
for run in docs/runs/*/; do
  [ -f "$run/card.json" ] || continue   # docs/runs/ablations/ holds runs cited by docs, not drawn
  name=$(basename "$run")
  policy="$run/checkpoints/policy_best.pt"; [ -f "$policy" ] || policy="$run/checkpoints/policy.pt"
  fishrl-eval -m policy="$policy" label="$name" eval=yaw_grid,yaw_manoeuvre,waypoints,line \
    hydra.sweep.dir="$root/$name" hydra/job_logging=disabled
done
fishrl-eval -m policy=baseline eval=yaw_grid,yaw_manoeuvre hydra.sweep.dir="$root/baseline_yaw" hydra/job_logging=disabled
fishrl-eval -m policy=baseline controller=stroke_fast eval=waypoints,line hydra.sweep.dir="$root/baseline_path" \
  hydra/job_logging=disabled
fishrl-figures "results=[$(find "$root" -name eval_meta.json -exec dirname {} \; | sort | paste -sd, -)]" out="$out"
