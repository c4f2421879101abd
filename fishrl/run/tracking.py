"""Experiment tracking: TorchRL loggers behind `logger=csv|tensorboard|mlflow|wandb`, plus a
pandas `metrics.csv` in every run directory (the learning curve and the resume checks read it)."""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path

import pandas as pd

from fishrl.config import LoggerConfig
from fishrl.errors import RunFileError
from fishrl.run.card import RunAbout, run_tags
from fishrl.run.files import atomic_write_text, path_safe

log = logging.getLogger(__name__)


def plain_torchrl_logs(stream=None) -> None:
    """TorchRL's console handler colours every line with ANSI codes, tty or not, so a redirected log
    (`fishrl-train ... > run.log`, a SLURM .out file) fills with escapes. Where `stream` (stdout) is
    not a terminal, its lines are written plain."""
    import sys

    stream = stream or sys.stdout
    if getattr(stream, "isatty", lambda: False)():
        return
    plain = logging.Formatter("%(asctime)s [%(name)s][%(levelname)s] %(message)s")
    for handler in logging.getLogger("torchrl").handlers:
        handler.setFormatter(plain)


MLFLOW_STORE = Path("outputs") / "mlflow.db"
"""MLflow's default store, relative to the working directory (where the default run folders,
outputs/train/..., live): every run and sweep started there lands in one store to compare them
in. `logger.mlflow_uri` names another."""

# the scalars TensorBoard's HParams table shows beside each run's hyper-parameters
HPARAM_METRICS = ("train/episode_reward", "eval/mean_abs_error_deg", "eval/held_5deg_last", "loss/critic")


def make_torchrl_logger(cfg: LoggerConfig, run_dir: Path, exp_name: str):
    """A TorchRL logger writing under `run_dir` (None for backend 'none'); MLflow's default store
    is `MLFLOW_STORE`."""
    from torchrl.record.loggers import get_logger

    exp_name = path_safe(exp_name)  # name=../../X and name=${oc.env:HOME} stay in the run folder
    if cfg.backend == "none":
        return None
    if cfg.backend == "csv":
        return get_logger("csv", logger_name=str(run_dir / "torchrl"), experiment_name=exp_name)
    if cfg.backend == "tensorboard":
        return get_logger("tensorboard", logger_name=str(run_dir / "tensorboard"), experiment_name=exp_name)
    if cfg.backend == "mlflow":  # get_logger would give a file store, which MLflow now refuses
        from torchrl.record.loggers.mlflow import MLFlowLogger

        if not cfg.mlflow_uri:
            MLFLOW_STORE.parent.mkdir(parents=True, exist_ok=True)
        uri = cfg.mlflow_uri or f"sqlite:///{MLFLOW_STORE.resolve()}"
        return MLFlowLogger(exp_name=exp_name, tracking_uri=uri, artifact_location=str(run_dir / "mlflow_artifacts"))
    import os

    os.environ.setdefault("WANDB_MODE", cfg.wandb_mode)
    return get_logger(
        "wandb",
        logger_name=str(run_dir),
        experiment_name=exp_name,
        wandb_kwargs={"project": cfg.project, "mode": cfg.wandb_mode},
    )


def flatten(config: dict, prefix: str = "") -> dict[str, float | int | str | bool]:
    """`{"agent": {"lr_actor": 1e-4}}` -> `{"agent.lr_actor": 1e-4}`: one filterable entry per key
    (lists and None become strings, which every tracker accepts)."""
    flat: dict[str, float | int | str | bool] = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten(value, f"{name}."))
        else:
            flat[name] = value if isinstance(value, (int, float, str, bool)) else str(value)
    return flat


def make_tracker(cfg: LoggerConfig, hparams: dict, about: RunAbout, run_dir: Path):
    """The TorchRL logger `cfg` for the run `about` names, with `hparams` (the run's config as a dict)
    recorded, flattened, as its hyper-parameters (None for logger=csv: metrics.csv is written by
    `MetricsLog` anyway).

    Its tags (`cards.run_tags`: the preset, the seed, the run folder) name the run in MLflow,
    `<experiment>_seed<seed>` (it would pick a random name), and go into the hyper-parameters
    elsewhere. TensorBoard's hyper-parameters are written into the run's own event file, so its
    HParams table shows them beside the run's scalars (`SummaryWriter.add_hparams`, which TorchRL
    calls, writes them into a sub-run of their own)."""
    tags = run_tags(about, run_dir)
    logger = make_torchrl_logger(cfg, run_dir, about["name"])
    if logger is None or not hasattr(logger, "log_hparams"):
        return logger
    flat = {**flatten(hparams), **flatten(tags, "run.")}
    try:
        if cfg.backend == "tensorboard":
            from torch.utils.tensorboard.summary import hparams as hparam_summaries

            writer = logger.experiment._get_file_writer()
            for summary in hparam_summaries(flat, dict.fromkeys(HPARAM_METRICS, 0.0)):
                writer.add_summary(summary)
        else:
            logger.log_hparams(flat)
        if cfg.backend == "mlflow":
            import mlflow

            name = f"{tags['experiment']}_seed{tags['seed']}"
            mlflow.set_tags({**{k: str(v) for k, v in tags.items()}, "mlflow.runName": name})
    except Exception as err:  # noqa: BLE001 - hparams are a convenience; the run goes on
        log.warning("the tracker refused the hyper-parameters: %s", err)
    return logger


def close_tracker(logger) -> None:
    """End the tracker's run, so the next job of a multirun in this process starts its own (TorchRL's
    loggers have no close; the class name is read so that neither wandb nor mlflow is imported)."""
    if logger is None:
        return
    if type(logger).__name__ == "WandbLogger":
        logger.experiment.finish()
    elif type(logger).__name__ == "MLFlowLogger":
        import mlflow

        mlflow.end_run()


class MetricsLog:
    """Rows of metrics, appended to `metrics.csv` and mirrored to a TorchRL logger."""

    def __init__(self, run_dir: Path, logger=None) -> None:
        self.path = run_dir / "metrics.csv"
        self.logger = logger
        self.rows: list[dict] = read_metrics(self.path).to_dict("records") if self.path.exists() else []

    def _write(self) -> None:
        """The whole table to a temporary file, then renamed over `metrics.csv`: a kill at any
        instant leaves the old table or the new one, never an empty or half-written file."""
        atomic_write_text(self.path, pd.DataFrame(self.rows).to_csv(index=False))

    def log(self, metrics: dict, step: int) -> None:
        row = {"frames": step, **{k: float(v) for k, v in metrics.items()}}
        self.rows.append(row)
        self._write()
        if self.logger is not None:
            for key, value in metrics.items():
                if value is not None and math.isfinite(float(value)):
                    self.logger.log_scalar(key, float(value), step=step)

    def truncate(self, frames: int) -> None:
        """Drop rows past `frames` (a resumed run repeats nothing it already logged)."""
        self.rows = [r for r in self.rows if r["frames"] <= frames]
        self._write()


def read_metrics(path: Path) -> pd.DataFrame:
    """A run's `metrics.csv`: an empty file is an empty table (written before its first row); a file
    that is not a metrics table (no numeric `frames` column) is refused naming it, never overwritten."""
    try:
        df = pd.read_csv(path)
    except pd.errors.EmptyDataError:
        log.warning("%s is empty: no metrics rows to keep", path)
        return pd.DataFrame(columns=["frames"])
    except (pd.errors.ParserError, UnicodeDecodeError) as err:
        raise RunFileError(f"{path} is not a metrics table ({err}); move it aside to train in this folder.") from None
    if "frames" not in df or not pd.api.types.is_numeric_dtype(df["frames"]) or df["frames"].isna().any():
        raise RunFileError(
            f"{path} has no numeric 'frames' column in every row, so it is not this tool's metrics table; "
            "move it aside to train in this folder."
        )
    return df


class CurvePlotter:
    """Draws `learning_curve.png` from `metrics.csv` at most every `interval_s` seconds, the first
    time `interval_s` after it is made, and whenever `force`d (the end of a run): a run shorter than
    `interval_s` draws once. See `LoggerConfig.plot_interval_s`."""

    def __init__(self, run_dir: Path, interval_s: float) -> None:
        self.metrics_csv, self.out_png = run_dir / "metrics.csv", run_dir / "learning_curve.png"
        self.interval_s, self.last = interval_s, time.monotonic()

    def __call__(self, force: bool = False) -> Path | None:
        now = time.monotonic()
        if not force and now - self.last < self.interval_s:
            return None
        self.last = now
        return plot_learning_curve(self.metrics_csv, self.out_png)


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
            "distill/loss",
            "eval/mean_abs_error_deg",
            "eval/settled",
            "eval/held_5deg_last",
        )
        if k in df and df[k].notna().any()
    ]
    if not keys:  # nothing to draw yet (e.g. only random warm-up rows so far)
        return None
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
    try:
        fig.savefig(out_png, dpi=100)
    except OSError as err:  # a full disk: the curve is a picture of metrics.csv, not worth ending the run
        import errno

        if err.errno != errno.ENOSPC:
            raise
        log.warning("%s not drawn: no space left on the device (metrics.csv and the checkpoints are intact)", out_png)
        return None
    finally:
        plt.close(fig)
    return out_png
