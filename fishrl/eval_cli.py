"""`fishrl-eval`: a learned policy or the classical baseline on an evaluation suite.

fishrl-eval policy=outputs/train/<run>/checkpoints/policy.pt eval=yaw_grid       # the last policy
fishrl-eval policy=outputs/train/<run>/checkpoints/policy_best.pt eval=yaw_grid  # the best validated one
fishrl-eval policy=outputs/train/<run> eval=yaw_grid                              # its policy_best.pt, else policy.pt
fishrl-eval policy=baseline eval=yaw_manoeuvre
fishrl-eval -m policy=<run>,<run>,baseline label=card eval=yaw_grid   # labels from each run's card.json
"""

from __future__ import annotations

import logging
from pathlib import Path

import pandas as pd
import torch
from omegaconf import DictConfig

from fishrl.agents.checkpoint import CheckpointError
from fishrl.config import EvalConfig, typed
from fishrl.errors import ConfigError
from fishrl.eval.policies import baseline_policy, check_trained_fish, policy_from_checkpoint
from fishrl.eval.suites import SUITES, evaluate
from fishrl.run.card import card_label, run_folder_of
from fishrl.run.job import hydra_job
from fishrl.run.preflight import check_eval
from fishrl.run.tracking import plain_torchrl_logs

log = logging.getLogger(__name__)


def run_eval(cfg: EvalConfig | DictConfig, out_dir: str | Path) -> pd.DataFrame:
    """Evaluate `cfg.policy` on `cfg.eval` and write the results into `out_dir`."""
    cfg = cfg if isinstance(cfg, EvalConfig) else typed(cfg, "evaluate")  # every check, before any work
    plain_torchrl_logs()
    torch.set_num_threads(cfg.torch_threads)
    if cfg.policy == "baseline":
        policy = baseline_policy(cfg.controller)
        obs_mode = cfg.obs_mode or "state"
        label = "baseline" if cfg.label in (None, "card") else cfg.label
    else:
        path = Path(cfg.policy)
        if not path.exists():
            raise CheckpointError(
                f"policy = {cfg.policy!r} does not exist; give a policy.pt, a training run directory, or "
                "policy=baseline."
            )
        if cfg.label == "card":
            label = card_label(run_folder_of(path) if path.is_file() else path)
        else:
            label = cfg.label or (path.parent.parent.name if path.is_file() else path.name)
        policy, obs_mode = policy_from_checkpoint(path)
        if cfg.obs_mode and cfg.obs_mode != obs_mode:
            raise ConfigError(f"obs_mode = {cfg.obs_mode!r} but the policy at {path} was trained with obs={obs_mode}.")
        if not cfg.other_fish:
            check_trained_fish(policy, cfg.fish)
    suite = cfg.eval.suite
    table = evaluate(
        suite, policy, obs_mode, out_dir, label, fish=cfg.fish, sim=cfg.sim, render=cfg.render, **cfg.eval.kwargs()
    )
    figure = SUITES.lookup(suite).figure  # a suite that has one: one policy's figure beside its tables
    if figure is not None:
        import fishrl.figures

        getattr(fishrl.figures, figure)({label: {"table": table}}, Path(out_dir))
    log.info("%s on %s:\n%s", label, suite, table.to_string(max_rows=40))
    return table


@hydra_job(preflight=check_eval)
def eval_job(cfg: DictConfig, job_dir: Path) -> dict:
    table = run_eval(cfg, job_dir)
    log.info("results in %s", job_dir.resolve())
    return {"rows": len(table)}
