#!/usr/bin/env bash
# make figures: Figs 7-10, paper_comparison.md and tables/ from every shipped run in docs/runs/
# (its validated policy_best.pt, else policy.pt) beside the classical baseline. No training; the
# tables come out byte for byte the same on every machine with the same torch build and CPU type
# (on another CPU type the networks round differently: docs/reproduction.md, "On another CPU").
#   bash sweeps/figures.sh [OUT_DIR=docs/figures] [RUNS_DIR=docs/runs] [SUITES=yaw_grid,yaw_manoeuvre,waypoints,line]
# e.g. the readings x termination grid (~3 min): make grid-figures, i.e.
#   bash sweeps/figures.sh docs/figures/grid docs/runs/grid yaw_grid,yaw_manoeuvre
set -euo pipefail
out=${1:-docs/figures}; runs=${2:-docs/runs}; suites=${3:-yaw_grid,yaw_manoeuvre,waypoints,line}
root=outputs/figures_eval; [ "$runs" = docs/runs ] || root=outputs/figures_eval_$(basename "$runs")
rm -rf "$root"
# one fishrl-eval per core (FIGURE_JOBS): each runs on 1 torch thread, so the tables are the same bytes
jobs_max=${FIGURE_JOBS:-$(nproc)}; pids=()
start() {
  "$@" & pids+=($!)
  while (( $(jobs -rp | wc -l) >= jobs_max )); do sleep 0.2; done
}
for run in "$runs"/*/; do
  [ -f "$run/card.json" ] || continue   # docs/runs/ablations/ holds runs cited by docs, not drawn
  name=$(basename "$run")
  policy="$run/checkpoints/policy_best.pt"; [ -f "$policy" ] || policy="$run/checkpoints/policy.pt"
  start fishrl-eval -m policy="$policy" label="$name" eval="$suites" \
    hydra.sweep.dir="$root/$name" hydra/job_logging=disabled
done
start fishrl-eval -m policy=baseline eval=yaw_grid,yaw_manoeuvre hydra.sweep.dir="$root/baseline_yaw" \
  hydra/job_logging=disabled
if [[ $suites == *waypoints* || $suites == *line* ]]; then
  start fishrl-eval -m policy=baseline controller=stroke_fast eval=waypoints,line hydra.sweep.dir="$root/baseline_path" \
    hydra/job_logging=disabled
fi
# set -e: a fishrl-eval that exits non-zero stops the script here. A failed job inside its
# multirun does not make it exit non-zero (the sweep goes on; its status.json says failed), so look:
# the committed figures are not redrawn without a run; the evaluations that worked stay in $root.
for pid in "${pids[@]}"; do wait "$pid" || true; done  # a failed job exits its sweep non-zero: said below, by name
if ! failed=$(python "$(dirname "$0")/failed_jobs.py" "$root"); then
  echo "figures.sh: $(echo "$failed" | wc -l) evaluation(s) failed, so $out was not redrawn:" >&2
  echo "$failed" >&2
  echo "fix the run named above (or move it out of $runs) and rerun make figures" >&2
  exit 1
fi
# docs/runs: Figs 7-10 show the recommended preset's runs (RECOMMENDED) beside the baseline and the
# paper; the other configurations get comparison_yaw_grid.png and their columns in paper_comparison.md.
# Other folders (docs/runs/grid, ...) draw every configuration in Figs 7-10 unless RECOMMENDED is set.
recommended=${RECOMMENDED:-}
if [ -z "$recommended" ] && [ "$runs" = docs/runs ]; then recommended=yaw_hold_l1_stronger; fi
fishrl-figures "results=[$(find "$root" -name eval_meta.json -exec dirname {} \; | sort | paste -sd, -)]" out="$out" \
  ${recommended:+recommended=$recommended}
