#!/usr/bin/env bash
# The two numbers that make yaw twitchy: yaw inertia J_z and quadratic damping K_M, x1 and x10.
fishrl-train -m experiment=fast_yaw fish.J_z=0.0035,0.035 fish.K_M=0.00105,0.0105 seed=0,1 hydra/launcher=joblib hydra.launcher.n_jobs=2 hydra.sweep.dir=multirun/fish_ablation "$@"
