"""Experiment tracking: TorchRL loggers behind `logger=csv|tensorboard|mlflow|wandb`, plus a
pandas `metrics.csv` in every run directory (the learning curve and the resume checks read it)."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from fishrl.configs import LoggerConfig


def make_torchrl_logger(cfg: LoggerConfig, run_dir: Path, exp_name: str):
    """A TorchRL logger writing under `run_dir` (None for backend 'none')."""
    from torchrl.record.loggers import get_logger

    if cfg.backend == "none":
        return None
    if cfg.backend == "csv":
        return get_logger("csv", logger_name=str(run_dir / "torchrl"), experiment_name=exp_name)
    if cfg.backend == "tensorboard":
        return get_logger("tensorboard", logger_name=str(run_dir / "tensorboard"), experiment_name=exp_name)
    if cfg.backend == "mlflow":  # get_logger would give a file store, which MLflow now refuses
        from torchrl.record.loggers.mlflow import MLFlowLogger

        uri = cfg.mlflow_uri or f"sqlite:///{(run_dir / 'mlflow.db').resolve()}"
        return MLFlowLogger(exp_name=exp_name, tracking_uri=uri, artifact_location=str(run_dir / "mlflow_artifacts"))
    import os

    os.environ.setdefault("WANDB_MODE", cfg.wandb_mode)
    return get_logger(
        "wandb",
        logger_name=str(run_dir),
        experiment_name=exp_name,
        wandb_kwargs={"project": cfg.project, "mode": cfg.wandb_mode},
    )


def make_tracker(cfg: LoggerConfig, run_dir: Path, exp_name: str, hparams: dict):
    """The TorchRL logger of `cfg` with the run's config recorded as its hyper-parameters."""
    logger = make_torchrl_logger(cfg, run_dir, exp_name)
    if logger is not None and hasattr(logger, "log_hparams"):
        try:
            logger.log_hparams(hparams)
        except Exception:  # noqa: BLE001 - hparams are a convenience
            pass
    return logger


class MetricsLog:
    """Rows of metrics, appended to `metrics.csv` and mirrored to a TorchRL logger."""

    def __init__(self, run_dir: Path, logger=None) -> None:
        self.path = run_dir / "metrics.csv"
        self.logger = logger
        self.rows: list[dict] = pd.read_csv(self.path).to_dict("records") if self.path.exists() else []

    def log(self, metrics: dict, step: int) -> None:
        row = {"frames": step, **{k: float(v) for k, v in metrics.items()}}
        self.rows.append(row)
        pd.DataFrame(self.rows).to_csv(self.path, index=False)
        if self.logger is not None:
            for key, value in metrics.items():
                if value is not None and math.isfinite(float(value)):
                    self.logger.log_scalar(key, float(value), step=step)

    def truncate(self, frames: int) -> None:
        """Drop rows past `frames` (a resumed run repeats nothing it already logged)."""
        self.rows = [r for r in self.rows if r["frames"] <= frames]
        pd.DataFrame(self.rows).to_csv(self.path, index=False)


def plot_learning_curve(metrics_csv: Path, out_png: Path) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    df = pd.read_csv(metrics_csv)
    if df.empty:
        return None
    keys = [
        k
        for k in (
            "train/episode_reward",
            "train/episode_length",
            "train/success",
            "loss/critic",
            "loss/actor",
            "eval/mean_abs_error_deg",
            "eval/settled",
        )
        if k in df
    ]
    fig, axes = plt.subplots(len(keys), 1, figsize=(8, 2.2 * len(keys)), sharex=True, squeeze=False)
    for ax, key in zip(axes[:, 0], keys):
        d = df[["frames", key]].dropna()
        ax.plot(d.frames, d[key], lw=0.8, alpha=0.5)
        if len(d) > 5:
            ax.plot(d.frames, d[key].rolling(max(2, len(d) // 20), min_periods=1).mean(), lw=1.8)
        ax.set_ylabel(key, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("env frames")
    fig.tight_layout()
    fig.savefig(out_png, dpi=100)
    plt.close(fig)
    return out_png
