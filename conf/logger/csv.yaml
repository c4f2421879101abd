backend: csv
project: fishrl
interval_frames: 1000
plot_interval_s: 60.0    # learning_curve.png at most this often (s), and at the end
mlflow_uri: null         # default: sqlite:///outputs/mlflow.db under the working directory: every run in one store
wandb_mode: offline      # offline works without an account
