backend: mlflow
project: fishrl
interval_frames: 1000
mlflow_uri: null         # default: sqlite:///<run_dir>/mlflow.db
wandb_mode: offline      # offline works without an account
