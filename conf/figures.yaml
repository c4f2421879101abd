# fishrl-figures: Figs 7-10 and paper_comparison.md from fishrl-eval result folders.
#   fishrl-figures 'results=[outputs/eval/yaw_grid/A,outputs/eval/yaw_grid/B]' out=docs/figures
results: []
out: docs/figures
hydra:
  run:
    dir: outputs/figures/${now:%Y-%m-%d_%H-%M-%S}
