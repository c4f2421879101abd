"""Training state: what a checkpoint holds beyond the policy (networks, targets, optimizers, OU
noise, counters, RNGs, the replay buffer), how it is written, and how `resume=` finds and checks it.

Everything is written atomically and read with `torch.load(weights_only=True)`. A checkpoint is
one generation: the replay buffer goes to a new file named by its frame count (`buffer-<frames>.pt`),
then `training_state.pt`, which names that file, replaces the last one: the state file is the one
pointer that switches generations. The previous state is kept as `training_state.prev.pt` with its
own buffer file, the fallback when the latest is corrupt or was never finished; files no state
names are deleted. A kill at any stage leaves one whole generation to resume, never a mixture.

Long because it is one file format, written and read: the generation writer, the resume finder,
the checks a resume must pass and the restore change together whenever the format does.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import random
from pathlib import Path
from typing import Any

import numpy as np
import torch

from fishrl.agents.checkpoint import STATE_FORMAT, CheckpointError, atomic_save, safe_load, save_policy, validated_path
from fishrl.config import AgentConfig, BufferConfig, DistillConfig, ObsConfig, problem_changes
from fishrl.learner import Learner, learner_name
from fishrl.replay import tensor_bytes
from fishrl.run.files import free_bytes
from fishrl.run.state import TrainState

log = logging.getLogger(__name__)

STATE_FILE, PREVIOUS_FILE = "training_state.pt", "training_state.prev.pt"
BUFFER_FORMAT = "fishrl-replay-buffer-v1"


def buffer_file(frames: int) -> str:
    return f"buffer-{frames:012d}.pt"


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)


def rng_state() -> dict:
    np_state = np.random.get_state()  # ("MT19937", keys, pos, has_gauss, cached)
    assert isinstance(np_state, tuple)
    state = {
        "torch": torch.get_rng_state(),
        "numpy_keys": torch.from_numpy(np_state[1].astype(np.int64)),
        "numpy_pos": int(np_state[2]),
        "python": json.dumps(random.getstate()[1]),
    }
    if torch.cuda.is_initialized():  # with device=cuda the exploration noise is drawn on the GPU
        state["cuda"] = torch.stack(torch.cuda.get_rng_state_all())  # one row per GPU: tensors only
    return state


def set_rng_state(state: dict) -> None:
    torch.set_rng_state(state["torch"])
    if "cuda" in state and torch.cuda.is_available():  # a CUDA run resumed on a CPU draws afresh anyway
        gpus = min(len(state["cuda"]), torch.cuda.device_count())
        torch.cuda.set_rng_state_all(list(state["cuda"][:gpus]))
    np.random.set_state(("MT19937", state["numpy_keys"].numpy().astype(np.uint32), state["numpy_pos"], 0, 0.0))
    random.setstate((3, tuple(json.loads(state["python"])), None))


def model_signature(obs: ObsConfig, agent: AgentConfig, distill: DistillConfig) -> dict:
    """What a checkpoint must match to be resumed: the networks and what they see, the algorithm,
    the n of the buffer's n-step rows, and the learner (`learner_name(distill)`: DAgger's state is
    not RL's)."""
    sig: dict[str, Any] = {
        "obs": dataclasses.asdict(obs),
        "actor": dataclasses.asdict(agent.actor),
        "critic": dataclasses.asdict(agent.critic),
    }
    sig.update(algorithm=agent.algorithm, n_steps=agent.n_steps, learner=learner_name(distill))
    return json.loads(json.dumps(sig))


def check_signature(state: dict, path: Path, signature: dict) -> None:
    if state.get("signature") != signature:
        raise CheckpointError(
            f"{path} was trained with another model/obs config:\n  saved: {state.get('signature')}\n"
            f"  now:   {signature}\nResume with the same obs and agent settings, or train into another folder "
            "(hydra.run.dir=...). Nothing was changed."
        )


def check_problem(state: dict, path: Path, problem: dict) -> None:
    """The checkpoint's `problem` against this command's; a state without that record is refused."""
    saved = state.get("problem")
    if not isinstance(saved, dict):
        raise CheckpointError(
            f"{path} holds no record of the problem it was trained on (fish, simulation, reward, observation, "
            "task, episodes), which a resume must match: it is torn or was written without one. Train into "
            "another folder (hydra.run.dir=...). Nothing was changed."
        )
    changes = problem_changes(saved, problem)
    if changes:
        shown = "; ".join(changes[:6]) + (f"; and {len(changes) - 6} more" if len(changes) > 6 else "")
        raise CheckpointError(
            f"{path} was trained on another problem than this command describes ({shown}). A resume goes on "
            "with the checkpoint's fish, simulation, reward, observation, task and episodes: drop those "
            "overrides, or train into another folder (hydra.run.dir=...). Nothing was changed."
        )


def load_resume_state(resume: str, run_dir: Path) -> tuple[dict, Path] | None:
    """The training state to resume from: `resume=auto` takes the latest good checkpoint in this run
    directory (none at all: a fresh start); a path (run directory or file) must hold a good one. A
    corrupt or partial file is reported and skipped for the previous generation, never loaded; when
    every generation is unreadable the resume is refused (a fresh start would rewrite the run's log)."""
    auto = str(resume) == "auto"  # with no checkpoint there at all: None, a fresh start
    base = run_dir if auto else Path(resume)
    if base.is_dir():
        candidates = [base / "checkpoints" / STATE_FILE, base / "checkpoints" / PREVIOUS_FILE]
    else:
        candidates = [base]
    errors = []
    for path in candidates:
        if not path.exists():
            continue
        try:
            return safe_load(path, STATE_FORMAT), path
        except CheckpointError as err:
            log.warning("skipping checkpoint: %s", err)
            errors.append(str(err))
    if errors:  # every generation there is unreadable: refused, never overwritten by a fresh start
        raise CheckpointError(
            f"cannot resume from {resume!r}: no readable training state in {candidates[0].parent} ("
            + "; ".join(errors)
            + "). Nothing was changed. Restore the files from a copy, or train into another folder "
            "(hydra.run.dir=...) to start again."
        )
    if auto:
        return None
    raise CheckpointError(
        f"cannot resume from {resume!r}: no {STATE_FILE} at {base}. Give a run directory or a {STATE_FILE}."
    )


def save_generation(path: Path, state: dict) -> None:
    """Atomically write a training state to `path`; the one it replaces becomes
    `training_state.prev.pt`, the fallback `load_resume_state` tries next."""
    if path.exists():
        path.replace(path.with_name(PREVIOUS_FILE))
    atomic_save(state, path)


def save_buffer(ckpt_dir: Path, buffer, frames: int) -> Path:
    """The replay buffer's own checkpoint state (`checkpoint_state`: tensors only, nothing that runs
    code on load) and the frame count it belongs to, in one atomically written file `buffer-<frames>.pt`."""
    payload = {"format": BUFFER_FORMAT, "frames": int(frames), **buffer.checkpoint_state()}
    return atomic_save(payload, ckpt_dir / buffer_file(frames))


def save_checkpoint(
    ckpt_dir: Path,
    learner: Learner,
    buffer_cfg: BufferConfig,
    state: dict,
    reserve: int = 0,
    policy_meta: dict | None = None,
) -> None:
    """One generation: `policy.pt` (with `policy_meta`), the learner's buffer file (if it has a
    buffer and `buffer.checkpoint`), then the training state naming it (the switch: the loop's
    `state`, the learner's `state_dict()`, the RNGs), then the files neither the new nor the
    previous state names are deleted. Free space is checked before any of it is written (`reserve`
    more bytes are kept free, e.g. for a memmap buffer still growing): a full disk stops the run
    with the last generation whole, its policy.pt among it."""
    frames = int(state["counters"]["frames"])
    buffer = learner.buffer
    with_buffer = buffer is not None and buffer_cfg.checkpoint and buffer_cfg.storage == "memory" and len(buffer) > 0
    need = learner.state_bytes() + (len(buffer) * transition_bytes(buffer) if with_buffer else 0)
    require_space(ckpt_dir, need + reserve, f"the checkpoint at {frames} frames")
    if policy_meta is not None:
        save_policy(ckpt_dir / "policy.pt", learner.actor, learner.spec, policy_meta)
    name = save_buffer(ckpt_dir, buffer, frames).name if with_buffer else None
    save_generation(
        ckpt_dir / STATE_FILE,
        {
            "format": STATE_FORMAT,
            "buffer_file": name or "",
            "signature": state["signature"],
            "problem": dict(state.get("problem") or {}),
            **learner.state_dict(),
            "counters": dict(state["counters"]),
            "validation_best": dict(state["best"]),
            "rng": rng_state(),
            "env_rng": learner.env.get_rng_state(),
            "loop": dict(state["loop"]),
        },
    )
    keep = {name} | {_named_buffer(ckpt_dir / PREVIOUS_FILE)}
    for old in ckpt_dir.glob("buffer-*.pt"):
        if old.name not in keep:
            old.unlink(missing_ok=True)


def _named_buffer(state_path: Path) -> str | None:
    try:
        return safe_load(state_path, STATE_FORMAT).get("buffer_file") or None
    except CheckpointError:
        return None


def transition_bytes(buffer) -> int:
    """Bytes one stored transition takes (all its tensors), as the buffer counts them."""
    return buffer.transition_bytes()


def require_space(folder: Path, need: int, what: str) -> None:
    """Refuse to write `need` bytes into `folder` (a disk error mid-write helps nobody): DiskFullError."""
    folder, free = free_bytes(folder)
    if need > free:
        raise DiskFullError(
            f"{what} needs ~{need / 1e6:.1f} MB in {folder}, which has {free / 1e6:.1f} MB free: free some space, "
            "or train into another folder (hydra.run.dir=...; buffer.scratch_dir=... for a memmap buffer)."
        )


class DiskFullError(OSError):
    """Not enough free space for a write the run needs; nothing was written."""


def require_memmap_space(cfg: BufferConfig, run_dir: Path, per_transition: int) -> None:
    """A memmap buffer that outgrows its disk ends the process with SIGBUS and no message: check its
    whole size at the start (less what its files already hold: a resumed run rewrites them)."""
    scratch = Path(cfg.scratch_dir or run_dir / "buffer")
    held = sum(f.stat().st_blocks * 512 for f in scratch.rglob("*") if f.is_file()) if scratch.exists() else 0
    require_space(scratch, cfg.size * per_transition - held, f"buffer.storage=memmap with buffer.size={cfg.size}")


def load_buffer(ckpt_dir: Path, buffer, frames: int, name: str | None = None) -> bool:
    """Refill the buffer from the training state's buffer file (`name`) if it belongs to it (same
    frame count); otherwise say why and start with an empty buffer. True when it was loaded."""
    path = ckpt_dir / Path(name or buffer_file(frames)).name  # a name, never a path out of the folder
    if not path.exists():
        if name:
            log.warning("replay buffer not restored: %s is missing; it refills from the environment", path)
        return False
    try:
        saved = safe_load(path, BUFFER_FORMAT, mmap=True)  # copied into the buffer from the file's pages
    except CheckpointError as err:
        log.warning("replay buffer not restored: %s; it refills from the environment", err)
        return False
    if saved["frames"] != frames:
        log.warning(
            "replay buffer not restored: %s belongs to frame %d, the training state to frame %d (another "
            "timeline); it refills from the environment",
            path,
            saved["frames"],
            frames,
        )
        return False
    frame_once = buffer.kind == "frame_once"
    if frame_once != ("frame_once" in saved):
        log.warning(
            "replay buffer not restored: %s was saved with buffer.frames_once=%s and this run has %s; "
            "it refills from the environment (run with the checkpoint's setting to keep it)",
            path,
            str(not frame_once).lower(),
            str(frame_once).lower(),
        )
        return False
    buffer.load_checkpoint_state(saved)
    return True


def restore_training_state(
    loaded: tuple[dict, Path],
    learner: Learner,
    buffer_cfg: BufferConfig,
    signature: dict,
    problem: dict,
) -> tuple[dict, dict, dict]:
    """Put a loaded training state back into the learner, RNGs, env and buffer -> (counters, best,
    the loop's bookkeeping); the checkpoint's signature and problem must be this command's. A file
    with the right format tag but torn or crafted contents (a missing field, a counter that is not a
    count) is a `CheckpointError` naming it."""
    state, path = loaded
    try:
        return _restore(state, path, learner, buffer_cfg, signature, problem)
    except CheckpointError:
        raise
    except (KeyError, TypeError, AttributeError, ValueError, IndexError, RuntimeError) as err:
        raise CheckpointError(
            f"{path} has the training-state format tag but not its contents ({type(err).__name__}: {err}); "
            "delete it: resume=auto falls back to the previous training state."
        ) from err


MAX_COUNT = 2**53  # counters beyond this are not counts a run reaches (and lose precision as floats)


def check_counters(counters: dict, path: Path) -> dict:
    """The training state's counters: non-negative whole numbers, or a `CheckpointError` naming the file
    (frames = -100 would truncate every metrics row on resume)."""
    counters["frames"]  # noqa: B018 - a state without it is refused (KeyError, named by the caller)
    for key, value in counters.items():
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < MAX_COUNT:
            raise CheckpointError(f"{path}: counters.{key} = {value!r} is not a count (a whole number >= 0).")
    return dict(counters)


def check_state(state: dict, path: Path, signature: dict, problem: dict) -> dict:
    """What an RL training state must hold to be resumed by this command -> its counters: counts,
    this model's signature and this problem; a missing field raises as it is."""
    counters = check_counters(dict(state["counters"]), path)
    check_signature(state, path, signature)
    check_problem(state, path, problem)
    return counters


def _restore(state, path, learner: Learner, buffer_cfg, signature, problem) -> tuple[dict, dict, dict]:
    counters = check_state(state, path, signature, problem)
    learner.load_state_dict(state)
    set_rng_state(state["rng"])
    learner.env.set_rng_state(state["env_rng"])
    buffer = learner.buffer
    if buffer is not None and buffer_cfg.storage == "memory":
        restored = load_buffer(path.parent, buffer, counters["frames"], state.get("buffer_file") or None)
        if not restored and not state.get("buffer_file"):  # buffer.checkpoint=false: said, not silent
            log.warning(
                "resume: NOT RESTORED: the replay buffer (not checkpointed: buffer.checkpoint=false). It starts "
                "empty and refills from the environment, so this run will not match a straight one; set "
                "buffer.checkpoint=true for an exact resume"
            )
    log.info("resumed from %s at %d frames (%d updates)", path, counters["frames"], counters["updates"])
    return counters, dict(state.get("validation_best", {})), dict(state.get("loop", {}))


# ------------------------------------------------------------------ the loop's checkpoints
class Checkpointer:
    """One run's checkpoints. `restore()` once at the start: the state of `resume=` (the learner,
    RNGs, env and buffer put back) or a fresh one; `save(state, wall_s)` at each checkpoint: the
    policy, then one generation (buffer file, training state; `save_checkpoint`); `save_best` and
    `save_validated`: the kept policies. A memmap buffer's disk space is checked when it is built,
    before any work."""

    def __init__(
        self, run_dir: Path, learner: Learner, buffer: BufferConfig, resume: str | None, signature: dict, problem: dict
    ) -> None:
        """`signature` (`model_signature`) and `problem` (`TrainConfig.problem`): what this command
        trains, which a resumed checkpoint must match and each new one records."""
        self.run_dir, self.learner, self.buffer_cfg, self.resume = run_dir, learner, buffer, resume
        self.signature, self.problem = signature, problem
        self.ckpt_dir = run_dir / "checkpoints"
        self.memmap = learner.buffer is not None and buffer.storage == "memmap"
        self.resumed = False
        self.per_transition = 0
        if self.memmap:
            fake = learner.env.fake_tensordict().select(*learner.keys, strict=False)
            self.per_transition = tensor_bytes(fake.values(True, True))
            require_memmap_space(buffer, run_dir, self.per_transition)

    def restore(self) -> TrainState:
        loaded = load_resume_state(self.resume, self.run_dir) if self.resume else None
        if loaded is None:
            return TrainState.resumed(TrainState().counters, {}, {})
        counters, best, loop = restore_training_state(
            loaded, self.learner, self.buffer_cfg, self.signature, self.problem
        )
        self.resumed = True
        return TrainState.resumed(counters, best, loop)

    def policy_meta(self, state: TrainState) -> dict:
        """What a policy checkpoint records of the run: its frames, task, fish and folder."""
        return {
            "frames": state.counters["frames"],
            "task": self.problem["task"],
            "fish": self.problem["fish"],  # fishrl-eval refuses another fish unless asked
            "run_dir": str(self.run_dir),
        }

    def save_best(self, state: TrainState) -> None:
        """policy_best.pt: the actor of the best validation so far (`state.best`, in its meta)."""
        meta = {**self.policy_meta(state), "validation": state.best}
        save_policy(self.ckpt_dir / "policy_best.pt", self.learner.actor, self.learner.spec, meta)

    def save_validated(self, state: TrainState, summary: dict) -> None:
        """With validation.keep_each: this validation's actor, whether best or not (`validated_path`)."""
        meta = {**self.policy_meta(state), "validation": summary}
        path = validated_path(self.ckpt_dir, state.counters["frames"])
        save_policy(path, self.learner.actor, self.learner.spec, meta)

    def save(self, state: TrainState, wall_s: float) -> None:
        buffer, buffer_cfg = self.learner.buffer, self.buffer_cfg
        reserve = (buffer_cfg.size - len(buffer)) * self.per_transition if self.memmap else 0  # a memmap still growing
        saved = {
            "counters": state.counters,
            "best": state.best,
            "signature": self.signature,
            "problem": self.problem,
            "loop": state.loop(wall_s),
        }
        save_checkpoint(self.ckpt_dir, self.learner, buffer_cfg, saved, reserve, self.policy_meta(state))
