#!/usr/bin/env bash
# The smoke test of the sweep machinery: two seeds of the debug experiment, in parallel with joblib
# or as local submitit jobs:  bash sweeps/debug_seeds_local.sh [joblib|submitit_local]
launcher=${1:-joblib}; shift || true
fishrl-train -m experiment=debug seed=0,1 hydra/launcher=$launcher hydra.sweep.dir=multirun/debug_seeds_$launcher "$@"
