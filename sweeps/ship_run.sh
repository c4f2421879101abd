#!/usr/bin/env bash
# Copy what a figure or a doc cites from a training run into docs/runs/<name>/ (policies, metrics,
# learning curve, card.json, config): a fresh clone then evaluates and redraws without training.
#   bash sweeps/ship_run.sh outputs/train/fast_yaw_pixels/<run> fast_yaw_pixels
# A shipped run is never replaced silently: an existing docs/runs/<name>/card.json stops it unless
# REPLACE=1 (move the old run elsewhere first if a doc still cites it). Also copies the run's
# rounds.csv (each validated round scored on other grids) and rounds.png when there are.
set -euo pipefail
run="${1:?usage: ship_run.sh RUN_DIR NAME}"; name="${2:?usage: ship_run.sh RUN_DIR NAME}"
case "/$name/" in  # a name under docs/runs (agent/<run> is one), never a path out of it
  //*|*/../*|*/./*|*//*) echo "error: NAME '$name' must be a relative name under docs/runs (no '..', '.' or leading '/')" >&2; exit 2 ;;
esac
[ -f "$run/card.json" ] || { echo "error: $run has no card.json (not a finished fishrl-train run)" >&2; exit 2; }
dest="docs/runs/$name"
if [ -f "$dest/card.json" ] && [ "${REPLACE:-0}" != 1 ]; then
  echo "error: $dest already holds a shipped run; move it first or rerun with REPLACE=1 to replace it" >&2; exit 2
fi
mkdir -p "$dest/checkpoints"
for f in card.json config.yaml command.txt final_metrics.json metrics.csv learning_curve.png rounds.csv rounds.png; do
  [ -f "$run/$f" ] && cp "$run/$f" "$dest/"
done
# one policy a run: the kept one (what the figures draw and policy=<run folder> means), else the last
if [ -f "$run/checkpoints/policy_best.pt" ]; then
  cp "$run/checkpoints/policy_best.pt" "$dest/checkpoints/"
else
  cp "$run/checkpoints/policy.pt" "$dest/checkpoints/"
fi
echo "shipped $run -> $dest"
