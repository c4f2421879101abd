#!/usr/bin/env bash
# A new seed of the one agent from nothing, in one command: the hold teacher (experiment=hold_fast), the
# go teacher (experiment=ablations/agent_commanded), then the student (STUDENT, agent_pixels by
# default; ablations/agent_commanded_distilled from state) taught by those two of the same seed,
# each stage in its own folder under OUT. The same command again goes on: a finished stage is
# skipped (its folder says complete), a stopped one resumes from its checkpoint.
#   bash sweeps/agent_seed.sh SEED [OUT=outputs/agent_seed<SEED>] [STUDENT=agent_pixels]
# OVERRIDES="..." is added to every stage's command line (the test runs it on debug=default).
# Here (2 cores, each stage alone on its core): the hold teacher ~75 s, the go teacher ~20 min, the
# state student ~4 min (docs/reproduction.md, "One agent").
set -euo pipefail
seed="${1:?usage: agent_seed.sh SEED [OUT] [STUDENT]}"
out="${2:-outputs/agent_seed$seed}"; student="${3:-agent_pixels}"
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
