#!/usr/bin/env bash
# What the image is worth: obs=pixels (CNN actor) vs obs=state (joint angles and rates), two seeds.
fishrl-train -m experiment=fast_yaw obs=pixels,state seed=0,1 hydra/launcher=joblib hydra.launcher.n_jobs=2 hydra.sweep.dir=multirun/obs_ablation "$@"
