#!/usr/bin/env bash
# The seed reproduction on a SLURM cluster through submitit (one job per seed; edit partition/time):
fishrl-train -m experiment=fast_yaw seed=0,1,2,3,4 hydra/launcher=submitit_slurm hydra.launcher.timeout_min=60 hydra.launcher.cpus_per_task=2 hydra.launcher.partition=cpu hydra.sweep.dir=multirun/cluster_seeds "$@"
