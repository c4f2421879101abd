#!/usr/bin/env bash
# Ship every finished training job of a reproduce.sh sweep into docs/runs/<DEST>/<label> (the
# label reproduce.sh evaluates it under), so make grid-figures redraws its figures on a fresh clone.
#   bash sweeps/ship_grid.sh multirun/reproduce_full [DEST=grid]
set -euo pipefail
root="${1:?usage: ship_grid.sh SWEEP_ROOT [DEST]}"; dest=${2:-grid}
here=$(dirname "$0")
for job in "$root"/train*/*/; do  # every training stage: train/, train_pixels/
  label=$(python "$here/run_label.py" "$job") || { echo "skipped $job: not complete" >&2; continue; }
  bash "$here/ship_run.sh" "$job" "$dest/$label"
done
