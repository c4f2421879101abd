# fishrl-figures: Figs 7-10 and paper_comparison.md from fishrl-eval result folders.
#   fishrl-figures 'results=[outputs/eval/yaw_grid/A,outputs/eval/yaw_grid/B]' out=docs/figures
results: []     # fishrl-eval result folders
runs: []        # training run folders: their validation curves against wall time
out: docs/figures
hydra:
  run:
    dir: outputs/figures/${now:%Y-%m-%d_%H-%M-%S}
