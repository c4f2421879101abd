#!/usr/bin/env bash
# One command from training to figures: a multirun over configurations x seeds, the yaw grid and
# the yaw manoeuvre of every policy (its validated policy_best.pt), then Figs 7-9 and
# paper_comparison.md with the seeds of each configuration pooled (mean +- 95 % CI).
#   bash sweeps/reproduce.sh smoke [DIR]   # 2 configurations x 2 seeds on debug settings, and one
#                                          # debug pixel job (~2 min; CI)
#   bash sweeps/reproduce.sh full  [DIR]   # obs=state: reward=paper,paper_text,no_alpha x early termination
#                                          # on/off x 5 seeds: 30 jobs of 7.5-17 min two at a time, ~2 h 45 min
#                                          # on 2 cores; seed is the outer loop, so a sweep cut short
#                                          # holds whole seeds, and re-running it resumes (resume=auto).
#                                          # Then the pixel preset, fast_yaw_pixels x 3 seeds, two at a
#                                          # time on one thread each (~49 min a job here: ~1 h 40 min more)
# Extra arguments after DIR go to both fishrl-train multiruns. LAUNCHER picks where the jobs run (default: joblib,
# two at a time), e.g. on a cluster:
#   LAUNCHER="hydra/launcher=submitit_slurm hydra.launcher.partition=cpu" bash sweeps/reproduce.sh full
#   LAUNCHER="hydra/launcher=ray hydra.launcher.ray.init.address=auto" bash sweeps/reproduce.sh full  # [ray] extra
set -euo pipefail
mode=${1:-smoke}; root=${2:-multirun/reproduce_$mode}; shift $(( $# > 2 ? 2 : $# ))
case "$mode" in
  smoke) train=(experiment=debug obs=state collector.total_frames=64 validation.interval_frames=32
                validation.duration_s=10 'reward=paper,hold' 'seed=0,1')
         pixels=(experiment=debug obs=pixels obs.size=64 obs.rho=2.5 collector.total_frames=64 validation.interval_frames=0
                 seed=0)
         suite=(eval.duration_s=10) ;;
  full)  train=('seed=0,1,2,3,4' 'experiment=fast_yaw,ablations/fast_yaw_hold' 'reward=paper,paper_text,no_alpha')
         pixels=(experiment=fast_yaw_pixels 'seed=0,1,2' torch_threads=1)
         suite=() ;;
  *) echo "usage: reproduce.sh smoke|full [DIR] [fishrl-train overrides]" >&2; exit 2 ;;
esac
read -r -a launcher <<< "${LAUNCHER:-hydra/launcher=joblib hydra.launcher.n_jobs=2}"
fishrl-train -m "${train[@]}" "${launcher[@]}" progress_bar=false \
  hydra.sweep.dir="$root/train" "$@"
fishrl-train -m "${pixels[@]}" "${launcher[@]}" progress_bar=false \
  hydra.sweep.dir="$root/train_pixels" "$@"
policies=()
for job in "$root"/train*/*/; do  # every training stage: train/, train_pixels/
  python "$(dirname "$0")/run_label.py" "$job" > /dev/null || continue  # complete jobs only
  policy="${job}checkpoints/policy_best.pt"; [ -f "$policy" ] || policy="${job}checkpoints/policy.pt"
  policies+=("\"$policy\"")
done
policies+=(baseline)
# one process for every evaluation (each fresh fishrl-eval costs ~6 s of imports); label=card names
# each policy from its run's card.json, as run_label.py does
fishrl-eval -m "policy=$(IFS=,; echo "${policies[*]}")" label=card eval=yaw_grid,yaw_manoeuvre \
  "${suite[@]}" hydra.sweep.dir="$root/eval" hydra/job_logging=disabled || true
# a failed job inside that multirun makes fishrl-eval exit non-zero once the others have run; the
# check below names it: no figures from a partial set of policies
if ! failed=$(python "$(dirname "$0")/failed_jobs.py" "$root/eval"); then
  echo "reproduce.sh: $(echo "$failed" | wc -l) evaluation(s) failed, so no figures were drawn:" >&2
  echo "$failed" >&2
  echo "fix the runs named above and rerun reproduce.sh (finished trainings and evaluations are kept)" >&2
  exit 1
fi
# the results in the order of their labels (the tables' columns: the baseline, then each configuration)
results=$(find "$root/eval" -name eval_meta.json | python -c "import json, sys
from pathlib import Path
metas = sorted(Path(line.strip()) for line in sys.stdin)
metas.sort(key=lambda p: json.loads(p.read_text())['policy'])
print(','.join(repr(str(p.parent)) for p in metas))")
fishrl-figures "results=[$results]" out="$root/figures"
echo "figures and paper_comparison.md: $root/figures"
