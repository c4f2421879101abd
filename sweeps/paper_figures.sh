#!/usr/bin/env bash
# Regenerate Figs 7-10 and paper_comparison.md from a trained yaw policy beside the classical
# baseline (stroke gains for the yaw suites, full-amplitude strokes for path following):
# One policy_best.pt on every suite (yaw_manoeuvre, yaw_grid, waypoints, line), the paper's way:
#   bash sweeps/paper_figures.sh outputs/train/agent/<run> [OUT_DIR=multirun/paper_figures/<time>/figures]
#   bash sweeps/paper_figures.sh docs/runs/agent_seed0/checkpoints/policy_best.pt my_figures
set -euo pipefail
policy=${1:?usage: paper_figures.sh RUN_DIR_OR_POLICY_PT [OUT_DIR]}
root=multirun/paper_figures/$(date +%Y-%m-%d_%H-%M-%S)
out=${2:-$root/figures}   # never docs/figures by default: make figures draws those
fishrl-eval -m policy="$policy" label=learned eval=yaw_grid,yaw_manoeuvre,waypoints,line hydra.sweep.dir="$root/learned"
fishrl-eval -m policy=baseline eval=yaw_grid,yaw_manoeuvre hydra.sweep.dir="$root/baseline_yaw"
fishrl-eval -m policy=baseline controller=stroke_fast eval=waypoints,line hydra.sweep.dir="$root/baseline_path"
fishrl-figures "results=[$(find "$root" -name eval_meta.json -exec dirname {} \; | sort | paste -sd, -)]" out="$out"
echo "Figs 7-10 and paper_comparison.md of $policy beside the baseline: $out"
