"""`fishrl-eval`: a learned policy or the classical baseline on an evaluation suite.

fishrl-eval policy=outputs/train/<run>/checkpoints/policy.pt eval=yaw_grid       # the last policy
fishrl-eval policy=outputs/train/<run>/checkpoints/policy_best.pt eval=yaw_grid  # the best validated one
fishrl-eval policy=outputs/train/<run> eval=yaw_grid                              # = .../policy.pt
fishrl-eval policy=baseline eval=yaw_manoeuvre
"""

from __future__ import annotations

import logging
from pathlib import Path

import hydra
import pandas as pd
import torch
from omegaconf import DictConfig, open_dict

from fishrl.agents.checkpoint import CheckpointError, check_policy_fits
from fishrl.config import to_plain
from fishrl.errors import ConfigError
from fishrl.evaluate import baseline_policy, evaluate, policy_from_checkpoint
from fishrl.runs import hydra_job
from fishrl.schema import validate_eval

log = logging.getLogger(__name__)


def run_eval(cfg: DictConfig, out_dir: str | Path | None = None) -> pd.DataFrame:
    """Evaluate `cfg.policy` on `cfg.eval` and write the results into `out_dir`."""
    out_dir = Path(out_dir or cfg.out_dir)
    with open_dict(cfg):
        cfg.out_dir = str(out_dir)
    validate_eval(cfg)
    torch.set_num_threads(int(cfg.torch_threads))
    suite_cfg = dict(to_plain(cfg.eval))
    suite = suite_cfg.pop("suite")
    if cfg.policy == "baseline":
        policy = baseline_policy(**to_plain(cfg.controller))
        obs_mode = cfg.obs_mode or "state"
        label = cfg.label or "baseline"
    else:
        path = Path(str(cfg.policy))
        if not path.exists():
            raise CheckpointError(
                f"policy = {cfg.policy!r} does not exist; give a policy.pt, a training run directory, or "
                "policy=baseline."
            )
        policy, obs_mode = policy_from_checkpoint(path)
        if cfg.obs_mode and cfg.obs_mode != obs_mode:
            raise ConfigError(f"obs_mode = {cfg.obs_mode!r} but the policy at {path} was trained with obs={obs_mode}.")
        label = cfg.label or (path.parent.parent.name if path.is_file() else path.name)
        from fishrl.agents.checkpoint import load_policy
        from fishrl.envs.factory import make_core

        ckpt = path / "checkpoints" / "policy.pt" if path.is_dir() else path
        _, spec, _ = load_policy(ckpt)
        probe = make_core(obs={"mode": obs_mode}, env={"num_envs": 1})
        check_policy_fits(spec, probe.vector_dim, probe.obs_cfg.size if probe.renderer else None, ckpt)
    table = evaluate(
        suite, policy, obs_mode, out_dir, label, fish=to_plain(cfg.fish), sim=to_plain(cfg.sim), **suite_cfg
    )
    log.info("%s on %s:\n%s", label, suite, table.to_string(max_rows=40))
    return table


@hydra_job
def _eval_job(cfg: DictConfig, job_dir: Path) -> dict:
    table = run_eval(cfg, job_dir)
    return {"rows": len(table)}


@hydra.main(version_base="1.3", config_path="conf", config_name="evaluate")
def main(cfg: DictConfig) -> None:
    _eval_job(cfg)


if __name__ == "__main__":
    main()
