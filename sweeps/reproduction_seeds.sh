#!/usr/bin/env bash
# The reproduction over seeds: fast_yaw with 3 seeds in parallel on this machine, then the yaw grid
# of each policy, then one table (mean +- std over seeds):
#   bash sweeps/reproduction_seeds.sh && fishrl-report multirun/reproduction_seeds
fishrl-train -m experiment=fast_yaw seed=0,1,2 hydra/launcher=joblib hydra.launcher.n_jobs=2 hydra.sweep.dir=multirun/reproduction_seeds "$@"
