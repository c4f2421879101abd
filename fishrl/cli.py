"""The `fishrl-*` commands: compose and check the config before any work, then run.

Each command composes its config, turns Hydra's and OmegaConf's errors into one message that names
the key and the fix (with a did-you-mean, which Hydra's own messages lack), builds the typed tree
(`OmegaConf.to_object` runs every `__post_init__` check), and only then hands over to
`@hydra.main`, which makes the run folder and runs the job. This module imports no torch, and
Hydra and the schemas only once a command gets past `--help`, so `--help` answers in well under a
second and a bad value in a fraction of the time a training run takes to start.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fishrl.errors import ConfigError

if TYPE_CHECKING:
    from omegaconf import DictConfig


def load_config(name: str, overrides: Sequence[str] = ()) -> tuple[DictConfig, Any]:
    """Compose conf/<name>.yaml with `overrides` and check it: (DictConfig, typed objects)."""
    from hydra import compose, initialize_config_module
    from hydra.core.global_hydra import GlobalHydra

    from fishrl.config import explain, typed

    GlobalHydra.instance().clear()
    with initialize_config_module("fishrl.conf", version_base="1.3"):
        try:
            cfg = compose(name, overrides=list(overrides))
        except Exception as err:  # noqa: BLE001 - composition errors, said in our words
            raise explain(err, name) from err
    GlobalHydra.instance().clear()
    return cfg, typed(cfg, name)


def check_before_run(name: str, argv: Sequence[str] | None = None) -> None:
    """Refuse a bad command line before Hydra makes a run folder (exit code 2, one message).

    A sweep (`-m`) is checked with the first value of each swept key, so a misspelt key or a bad
    value is said once, before any job starts (each job checks its own values again); with
    `--config-name X` the config is X. Left to Hydra: its other flags (`--cfg`, `--info`, ...).
    """
    args = list(sys.argv[1:] if argv is None else argv)
    if args in (["--help"], ["-h"]):
        print_help(name)
        raise SystemExit(0)
    print_version_if_asked(name, args)
    for flag in ("--config-name", "-cn"):
        if flag in args and args.index(flag) + 1 < len(args):
            at = args.index(flag)
            name, args = args[at + 1], args[:at] + args[at + 2 :]
    flags = {a for a in args if a.startswith("-")}
    if flags - {"-m", "--multirun"}:
        return
    overrides = [a for a in args if not a.startswith("-")]
    try:
        checked_config(name, first_of_each_sweep(overrides) if flags else overrides)
    except ConfigError as err:
        print(f"Error: {err}", file=sys.stderr)
        raise SystemExit(2) from None
    except Exception:  # noqa: BLE001 - anything else: Hydra reports it as it always has
        return


def checked_config(name: str, overrides: Sequence[str] = ()) -> Any:
    """The typed config of conf/<name>.yaml with `overrides`, having passed what is checked before a
    run folder exists: the schema's values, and for training this machine (`check_machine`: its
    GPU, its memory) and the teachers it reads, for an evaluation its memory. ConfigError if not."""
    from fishrl.run.preflight import check_eval, check_run

    _, typed_cfg = load_config(name, overrides)
    if name == "train":
        check_run(typed_cfg)
    elif name == "evaluate":
        check_eval(typed_cfg)
    return typed_cfg


def first_of_each_sweep(overrides: list[str]) -> list[str]:
    """A sweep's overrides with each swept key at its first value (`seed=0,1` -> `seed=0`); a key
    swept over an interval (Optuna's) is left to the sweeper."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    first = []
    for parsed, text in zip(OverridesParser.create().parse_overrides(overrides), overrides):
        if not parsed.is_sweep_override():
            first.append(text)
            continue
        try:
            value = next(iter(parsed.sweep_string_iterator()))
        except (StopIteration, ValueError, TypeError):  # an interval: nothing to enumerate
            continue
        prefix = "++" if text.startswith("++") else "+" if text.startswith("+") else "~" if text.startswith("~") else ""
        first.append(f"{prefix}{parsed.key_or_group}={value}")
    return first


COMMANDS = {"evaluate": "eval"}  # a config's name -> its command's, where they differ


def print_version_if_asked(name: str, args: Sequence[str]) -> None:
    """`fishrl-<command> --version`: the package's version, and exit."""
    if list(args) == ["--version"]:
        from fishrl import __version__

        print(f"fishrl-{COMMANDS.get(name, name)} (fishrl) {__version__}")
        raise SystemExit(0)


def print_help(name: str) -> None:
    """The command's own help (`hydra.help.template` in conf/<name>.yaml), printed directly: Hydra's
    `--help` lists every group of the shared conf/ folder first, deep-copying the ConfigStore some
    140 times (~1.5 s of CPU) for options this template does not show. `--hydra-help` is Hydra's."""
    import yaml

    conf = yaml.safe_load((Path(__file__).parent / "conf" / f"{name}.yaml").read_text())
    print(conf["hydra"]["help"]["template"])


def quiet_sacct_fallback(record) -> bool:
    """A logging filter for submitit: its SLURM launcher asks `sacct` for each job's state on every
    poll and, on a cluster that keeps no accounting (no slurmdbd), warns that it falls back to
    `squeue`, every few seconds of a sweep; that warning alone is dropped."""
    return "Bypassing sacct error" not in record.getMessage()


def run_hydra(config_name: str, job: Callable[[DictConfig], Any]) -> Any:
    """`@hydra.main` around `job` on conf/<config_name>.yaml, built when the command runs (config_path
    is relative to this module, fishrl/conf), with the schemas registered first."""
    import logging

    import hydra

    import fishrl.config  # noqa: F401 - registers the schemas (train_schema, ...) in Hydra's ConfigStore

    logging.getLogger("submitit").addFilter(quiet_sacct_fallback)
    try:
        return hydra.main(version_base="1.3", config_path="conf", config_name=config_name)(job)()
    except KeyboardInterrupt:  # Ctrl-C: said in a line (the job's status says "stopped"), no traceback
        print("fishrl: interrupted (Ctrl-C); run the same command again to go on", file=sys.stderr)
        raise SystemExit(130) from None


def _train(cfg: DictConfig) -> float | None:
    from fishrl.train import train_job

    return train_job(cfg)


def _evaluate(cfg: DictConfig) -> None:
    from fishrl.eval_cli import eval_job

    eval_job(cfg)


def _design(cfg: DictConfig) -> tuple[float, float, float]:
    from fishrl.design import design_job

    return design_job(cfg)


def _simulate(cfg: DictConfig) -> None:
    from fishrl.simulate import simulate_job

    simulate_job(cfg)


def resume_in_place(argv: list[str]) -> list[str]:
    """`resume=<run dir>` (or its `checkpoints/training_state*.pt`) continues in that run's own folder:
    `hydra.run.dir=<run> resume=auto`, so its history, learning curve and status stay one. Where
    the command line names another `hydra.run.dir` too, that is kept (a deliberate copy), and said."""
    resumes = [a for a in argv if a.startswith("resume=")]
    if not resumes or "-m" in argv or "--multirun" in argv:
        return argv
    target = Path(resumes[-1].split("=", 1)[1])
    if str(target) not in ("auto", "null", "None") and not target.exists():  # before Hydra makes a folder
        print(
            f"Error: resume = {str(target)!r} does not exist; give a run folder or its training_state.pt.",
            file=sys.stderr,
        )
        raise SystemExit(2)
    if target.is_file() and target.parent.name == "checkpoints":
        target = target.parent.parent
    if not (target / "checkpoints").is_dir():
        return argv  # auto, or a path the job will refuse with its own message
    run_dirs = [Path(a.split("=", 1)[1]) for a in argv if a.startswith("hydra.run.dir=")]
    if run_dirs:
        same = run_dirs[-1].resolve() == target.resolve()
        where = "in place" if same else "into the hydra.run.dir given, a separate folder"
        print(f"resume: continuing {target} {where}", file=sys.stderr)
        return argv
    print(f"resume: continuing {target} in place", file=sys.stderr)
    return [a for a in argv if not a.startswith("resume=")] + ["resume=auto", f"hydra.run.dir={target}"]


def train() -> None:
    """`fishrl-train`: DDPG on the batched fish env (fishrl/train.py)."""
    sys.argv[1:] = resume_in_place(sys.argv[1:])
    check_before_run("train")
    run_hydra("train", _train)


def evaluate() -> None:
    """`fishrl-eval`: a policy or the baseline on an evaluation suite (fishrl/eval_cli.py)."""
    check_before_run("evaluate")
    run_hydra("evaluate", _evaluate)


def simulate() -> None:
    """`fishrl-simulate`: the fish model open loop (fishrl/simulate.py)."""
    check_before_run("simulate")
    run_hydra("simulate", _simulate)


def design() -> None:
    """`fishrl-design`: a design of the fish under fixed gaits; `-m +tune=design` the study (fishrl/design.py)."""
    check_before_run("design")
    run_hydra("design", _design)


def figures() -> None:
    """`fishrl-figures`: Figs 7-10 from fishrl-eval results (fishrl/figures.py). Its own `--help`;
    nothing to draw is an error (exit 2), not a silent success."""
    args = sys.argv[1:]
    if args in (["--help"], ["-h"]):
        print_help("figures")
        raise SystemExit(0)
    print_version_if_asked("figures", args)
    given = {a.split("=", 1)[0].lstrip("+") for a in args if "=" in a}
    if not given & {"results", "runs"}:
        print(
            "Error: nothing to draw: give results=[<fishrl-eval folders>] or runs=[<training runs>] "
            "(fishrl-figures --help).",
            file=sys.stderr,
        )
        raise SystemExit(2)
    sys.argv[1:] = figures_into_out(args)
    from fishrl.figures import _main

    _main()


def figures_into_out(args: list[str]) -> list[str]:
    """With `out=<folder>`, fishrl-figures runs in that folder, writes no `.hydra/` there and logs to
    the console only: its own dated folder (outputs/figures/<time>) would hold nothing but a log,
    and a log or Hydra's files would be strays among the figures of `out=docs/figures`. A
    `hydra.run.dir` or `hydra/job_logging` given on the command line is kept."""
    outs = [a.split("=", 1)[1] for a in args if a.startswith("out=")]
    if (
        not outs
        or outs[-1] in ("null", "None", "")
        or any(a.startswith(("hydra.run.dir=", "hydra/job_logging=")) for a in args)
    ):
        return args
    return [*args, f"hydra.run.dir={outs[-1]}", "hydra.output_subdir=null", "hydra/job_logging=stdout"]


def report() -> None:
    """`fishrl-report`: a sweep's jobs in one table (fishrl/report.py; argparse, pandas once parsed)."""
    print_version_if_asked("report", sys.argv[1:])
    from fishrl.report import main

    main()
