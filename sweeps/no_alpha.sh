#!/usr/bin/env bash
# The angle-of-attack ablation: the paper's reward vs Q_alpha = 0, with and without early
# termination, over two seeds (8 jobs, two at a time, ~50 min here), then one table:
#   bash sweeps/no_alpha.sh && fishrl-report multirun/no_alpha
fishrl-train -m experiment=fast_yaw,ablations/fast_yaw_hold reward=paper,no_alpha seed=0,1 hydra/launcher=joblib hydra.launcher.n_jobs=2 hydra.sweep.dir=multirun/no_alpha "$@"
