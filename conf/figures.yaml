# fishrl-figures: Figs 7-10 and paper_comparison.md from fishrl-eval result folders.
#   fishrl-figures 'results=[outputs/eval/yaw_grid/A,outputs/eval/yaw_grid/B]' out=docs/figures
results: []     # fishrl-eval result folders
runs: []        # training run folders: their validation curves against wall time
out: null      # where the figures go; null: this command's own folder (outputs/figures/<time>), never docs/
recommended: null   # a configuration (e.g. yaw_hold_l1_stronger): Figs 7-10 show it, the baseline and the paper;
                    # comparison_yaw_grid.png every configuration in its own panel. null: all in Figs 7-10
hydra:
  help:
    app_name: fishrl-figures
    template: |-
      fishrl-figures: Figs 7-10, paper_comparison.md and tables/ from fishrl-eval result folders.

        fishrl-figures 'results=[outputs/eval/yaw_grid/A,outputs/eval/yaw_grid/B]' out=my_figures
        fishrl-figures 'runs=[outputs/train/agent/A]'      validation curves of training runs

      Keys
        results   fishrl-eval result folders (each with eval_meta.json); one label per policy,
                  seeds pooled by their label's _seed<N> suffix
        runs      training run folders (metrics.csv): their validation curves against wall time
        out       the output folder; default: this command's own (outputs/figures/<time>).
                  make figures writes docs/figures (bash sweeps/figures.sh docs/figures).
        recommended  a configuration (a label without _seed<N>): Figs 7-10 show it beside the
                  baseline and the paper, comparison_yaw_grid.png every configuration apart;
                  default null: every configuration in Figs 7-10
      At least one of results or runs is needed. Docs: README.md, docs/reproduction.md.
  run:
    dir: outputs/figures/${now:%Y-%m-%d_%H-%M-%S}
