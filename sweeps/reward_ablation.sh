#!/usr/bin/env bash
# The Q/R reward ablation: R on the voltages (paper) vs on the inputs, and a heavier heading weight,
# each over two seeds:  fishrl-report multirun/reward_ablation
fishrl-train -m experiment=fast_yaw reward=paper,paper_inputs 'reward.Q=[2.0,0.05,2000.0,0.01],[20.0,0.05,2000.0,0.01]' seed=0,1 hydra/launcher=joblib hydra.launcher.n_jobs=2 hydra.sweep.dir=multirun/reward_ablation "$@"
