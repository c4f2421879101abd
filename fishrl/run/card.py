"""What a run is: its `card.json` (experiment, observation, algorithm, reward, seed, frames, wall
time, device, commit, overrides, and each sitting of a run that spanned several processes), the
label a figure pools it under, and the tags that name it in a tracker's store."""

from __future__ import annotations

import json
import time
from pathlib import Path

from fishrl.errors import RunFileError
from fishrl.run.files import to_json

CARD = "card.json"


def git_commit(path: Path | None = None) -> str | None:
    """The commit of the code that ran (suffixed '+dirty' when the tree had changes); None outside git."""
    import subprocess

    where = str(path or Path(__file__).resolve().parent)
    try:
        head = subprocess.run(
            ["git", "-C", where, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", where, "status", "--porcelain", "--untracked-files=no", "--", ":(top)fishrl", ":(top)conf"],
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return head + ("+dirty" if dirty else "")


def host_name() -> str:
    """The machine a run ran on, as a card names it: CPU model, cores this process may use, and the
    widest vector unit (`AMD EPYC, 2 cores, avx512f`), read from /proc/cpuinfo where there is one."""
    import os
    import platform

    model, flags = platform.processor() or platform.machine(), set()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name":
                model = value.strip()
            elif key.strip() == "flags":
                flags = set(value.split())
    except OSError:
        pass
    vector = next((f for f in ("avx512f", "avx2", "avx", "neon", "asimd") if f in flags), "")
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return ", ".join(x for x in (model, f"{cores} cores", vector) if x)


RunAbout = dict
"""What a run is, as its config says (`fishrl.train.run_about`): name, obs, algorithm, reward_Q,
terminate_on_target, seed, torch_threads, and the teachers (None without). The card and the
tracker's tags are made from it, so neither reads the training config."""


def run_tags(about: RunAbout, run_dir: Path) -> dict:
    """What names a run in a tracker's store: the preset (experiment=...), the seed and the run folder
    (`make_tracker` names the run `<experiment>_seed<seed>` from them)."""
    experiment = hydra_choices()[0].get("experiment") or about["name"]
    return {"experiment": experiment, "seed": int(about["seed"]), "run_dir": str(Path(run_dir).resolve())}


def hydra_choices() -> tuple[dict, list[str]]:
    """(group -> chosen option, the command-line overrides) of the running Hydra job; empty outside one."""
    try:
        from hydra.core.hydra_config import HydraConfig

        hc = HydraConfig.get()
    except (ImportError, ValueError):
        return {}, []
    return dict(hc.runtime.choices), list(hc.overrides.task)


def run_folder_of(policy_path: str | Path) -> Path:
    """The fishrl-train run folder a checkpoint sits in (<run>/checkpoints/<policy>.pt), where its
    card.json and config.yaml are."""
    return Path(policy_path).resolve().parent.parent


def teacher_card(policy_path: str) -> dict:
    """What a distilled run's card records of its teacher: the checkpoint, and from the teacher's own
    card (beside its checkpoints/ folder, when there is one) its experiment, seed, frames and wall_s."""
    out: dict = {"policy": str(policy_path)}
    card = run_folder_of(policy_path) / CARD
    try:
        data = json.loads(card.read_text())
    except (OSError, ValueError):
        return out
    if isinstance(data, dict):
        out.update({k: data.get(k) for k in ("experiment", "obs", "seed", "frames", "wall_s", "commit")})
    return out


def card_label(run_dir: Path) -> str:
    """A run's label from its card.json, `<experiment>[_<obs>][_<algorithm>]_<reward>_<term|hold>_seed<N>`
    (term: early termination on reaching the target; the observation only where the experiment's
    name does not say it, never for obs=state; the algorithm only for TD3 and SAC): `fishrl-eval
    label=card`, and what reproduce.sh gives each run, so that fishrl-figures pools labels that
    differ only in their _seed<N>."""
    path = Path(run_dir) / CARD
    try:
        card = json.loads(path.read_text())
        experiment, obs, reward, seed = (card[k] for k in ("experiment", "obs", "reward", "seed"))
        term = "term" if card["terminate_on_target"] else "hold"
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise RunFileError(
            f"label=card reads the run's {path}, which is missing or incomplete ({err!r}); name the policy "
            "yourself with label=<name>."
        ) from None
    if obs != "state" and obs not in experiment:
        experiment += f"_{obs}"
    algorithm = card.get("algorithm") or "ddpg"
    if algorithm not in ("ddpg", "distill") and algorithm not in experiment:  # td3, sac: never pooled with DDPG
        experiment += f"_{algorithm}"
    return f"{experiment}_{reward}_{term}_seed{seed}"


def write_card(run_dir: Path, about: RunAbout, final: dict) -> dict:
    """`card.json`: what a shipped run is (experiment, obs, algorithm, reward, seed, frames, wall_s,
    device, commit, overrides), so a figure drawn from it names where it came from."""
    choices, overrides = hydra_choices()
    sittings = final.get("sittings") or []  # each process that trained it, its device among the rest
    devices = sorted({str(s.get("device", "unknown")) for s in sittings})  # unknown: recorded before devices were
    card = {
        "experiment": choices.get("experiment") or about["name"],
        "name": about["name"],
        "obs": about["obs"],
        "algorithm": about["algorithm"],
        "reward": choices.get("reward"),
        "reward_Q": list(about["reward_Q"]),
        "terminate_on_target": bool(about["terminate_on_target"]),
        "seed": int(about["seed"]),
        "frames": int(final.get("frames", 0)),
        "updates": int(final.get("updates", 0)),
        "episodes": int(final.get("episodes", 0)),
        "wall_s": round(float(final.get("wall_s", 0.0)), 1),
        "torch_threads": int(about["torch_threads"]),
        "device": " + ".join(devices) or None,
        "host": host_name(),
        "commit": git_commit(),
        "overrides": overrides,
        "validation_best": final.get("validation_best"),
        "time_to_target": final.get("time_to_target"),
        "finished": time.strftime("%Y-%m-%d %H:%M:%S"),
    }
    if sittings:  # each process that trained it: start, commit, frames, device, buffer, seconds
        card["sittings"] = sittings
    if about["teacher"]:  # the teacher's own training is counted apart from this run's wall_s
        card["teacher"] = teacher_card(about["teacher"])
        if about["hold_teacher"]:  # it labels the hold episodes, `teacher` the go episodes
            card["hold_teacher"] = teacher_card(about["hold_teacher"])
    (run_dir / CARD).write_text(to_json(card, indent=2) + "\n")
    return card
