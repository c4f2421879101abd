#!/usr/bin/env bash
# A new seed of the one agent from nothing, in one command: the hold teacher (experiment=hold_fast), the
# go teacher (experiment=ablations/agent_commanded), then the student (STUDENT: the state agent,
# ablations/agent_commanded_distilled, by default) taught by those two of the same seed, each stage
# in its own folder under OUT. The same command again goes on: a finished stage is skipped (its
# folder says complete), a stopped one resumes from its checkpoint.
#   bash sweeps/agent_seed.sh SEED [OUT=outputs/agent_seed<SEED>] [STUDENT=ablations/agent_commanded_distilled]
# OVERRIDES="..." is added to every stage's command line (the test runs it on debug=default).
# Here (2 cores): 11-19 min a seed; the student card's wall_s plus its teachers' 661-1,061 s over
# seeds 5-9, every one-agent target met in each (docs/reproduction.md, "A new seed from nothing").
# STUDENT=agent_pixels_hold_fast teaches the image agent instead (~21-26 min more). This script does
# not check the hold teacher; sweeps/hold_margin.py does (docs/reproduction.md, "One agent").
set -euo pipefail
seed="${1:?usage: agent_seed.sh SEED [OUT] [STUDENT]}"
out="${2:-outputs/agent_seed$seed}"; student="${3:-ablations/agent_commanded_distilled}"
read -r -a extra <<< "${OVERRIDES:-}"
stage() {  # stage NAME OVERRIDES...: one fishrl-train into $out/NAME
  local name=$1; shift
  echo "agent_seed.sh: seed $seed, $name -> $out/$name" >&2
  fishrl-train "$@" seed="$seed" hydra.run.dir="$out/$name" "${extra[@]}"
}
stage hold experiment=hold_fast
stage go experiment=ablations/agent_commanded
stage student experiment="$student" distill.teacher="$out/go/checkpoints/policy_best.pt" \
  distill.hold_teacher="$out/hold/checkpoints/policy_best.pt"
echo "agent_seed.sh: the one agent of seed $seed: $out/student/checkpoints/policy_best.pt" >&2
