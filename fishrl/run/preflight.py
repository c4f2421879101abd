"""Checks made before a run folder is touched: what a command asks of the files it reads (the
checkpoint it resumes) and of the sweep it runs in, as opposed to the config schemas' checks of
the values alone.

One step, called by the Hydra job wrapper before it writes the folder's `.hydra/` files and
`status.json` (a programmatic `train()` refuses the same checkpoints at its restore, before it
writes `config.yaml`): a refused command leaves every file of the run it names as it was (its own
log line aside), so the run's original command still resumes it.
"""

from __future__ import annotations

import os
from pathlib import Path

from omegaconf import DictConfig

from fishrl.config import EvalConfig, TrainConfig, typed
from fishrl.config.machine import check_memory, gpu_memory_bytes, resolve_device
from fishrl.errors import CheckpointError, ConfigError


def check_train(cfg: TrainConfig | DictConfig, run_dir: Path) -> None:
    """Refuse a training that cannot give what its command asks: one this machine cannot hold
    (`check_machine`), a sweeper that optimises the run's return value with validation off
    (`check_objective`), teachers that are not policies (`check_teachers`), or a resume that cannot
    go on (`check_resumable`). A value the schema refuses is left to the job, which records it as its
    failure (a sweep's table then shows the job failed, and why)."""
    if not isinstance(cfg, TrainConfig):
        try:
            cfg = typed(cfg, "train")
        except ConfigError:
            return
    check_run(cfg)
    check_objective(cfg)
    check_resumable(cfg, Path(run_dir))


def check_run(cfg: TrainConfig) -> None:
    """What any training checks before its folder, however it is started (`fishrl-train`, a sweep's
    job, `fishrl.train.train`): this machine (`check_machine`) and the teachers (`check_teachers`)."""
    check_machine(cfg)
    check_teachers(cfg)


def check_machine(cfg: TrainConfig) -> None:
    """Refuse a run this machine cannot hold: a GPU it does not have (`device=cuda` on a CPU node,
    `cuda:2` where there are two), or a memory estimate (`train_memory_bytes`) beyond its RAM or
    its GPU's memory (the in-memory replay buffer lives on the GPU). The schema checks values only,
    so a GPU run's config builds on a login node; this runs where the run is to run, before its
    folder exists."""
    device = run_device(cfg)  # refuses a GPU this machine lacks (distillation, on the CPU, asks none)
    on_gpu = device.startswith("cuda") and cfg.buffer.storage == "memory"
    parts = train_memory_bytes(cfg, buffer_on_gpu=on_gpu)
    if on_gpu:
        gpu = {k: parts.pop(k) for k in list(parts) if k.startswith("replay")}
        check_memory(gpu, "fishrl-train", gpu_memory_bytes(device), f"GPU memory ({device})", "the GPU's")
    check_memory(parts, "fishrl-train")
    granted = os.environ.get("SLURM_MEM_PER_NODE")  # MB: a SLURM job's --mem (hydra/launcher=slurm: cluster.mem_gb)
    if granted and granted.isdigit():
        where = f"the SLURM job's memory (--mem={granted}M; raise cluster.mem_gb)"
        check_memory(parts, "fishrl-train", int(granted) * 2**20, where, "its")


def run_device(cfg: TrainConfig) -> str:
    """The device a training run uses: `resolve_device(cfg.device)`; distillation's is the CPU."""
    return "cpu" if cfg.distill.teacher is not None else resolve_device(cfg.device)


def train_memory_bytes(cfg: TrainConfig, buffer_on_gpu: bool = False) -> dict[str, int]:
    """What a run holds in memory at most, by its largest parts (bytes): the replay buffer (memory
    storage, filled to min(size, total_frames) transitions; a pixel transition holds its image and
    the next; on a GPU all `size` of them, since a GPU commits what the buffer allocates at its
    first batch where the host's untouched pages cost nothing), one collected batch, and the env's
    images (the frame, the previous mask and the overlay per fish)."""
    image = cfg.obs.channels * cfg.obs.size**2 if cfg.obs.images else 0
    transition = 2 * image + 2 * 4 * 32  # uint8 images, float32 vectors and the privileged state
    frame = transition + 4 * 32  # a collected frame also carries its info entries
    held = cfg.buffer.size if buffer_on_gpu else min(cfg.buffer.size, cfg.collector.total_frames)
    if cfg.distill.teacher is not None:  # no replay buffer: the aggregate of labelled frames instead
        d = cfg.distill
        kept = min(d.dataset_size, d.iterations * d.frames_per_iteration)
        return {
            "distillation data (distill.dataset_size)": kept * (image + 4 * 32),
            "collected round (distill.frames_per_iteration)": d.frames_per_iteration * (image + 4 * 32),
            "env images (env.num_envs x obs.size^2)": cfg.env.num_envs * 4 * image,
        }
    a = cfg.agent
    draws = -(-cfg.collector.frames_per_batch * a.utd_ratio // 1)  # updates drawn at once (train.py)
    return {
        "replay buffer (buffer.size)": held * transition if cfg.buffer.storage == "memory" else 0,
        "collected batch (collector.frames_per_batch)": cfg.collector.frames_per_batch * frame,
        "env images (env.num_envs x obs.size^2)": cfg.env.num_envs * 4 * image,
        **network_bytes(cfg),
        "the update's draw (agent.utd_ratio x collector.frames_per_batch)": int(draws * a.batch_size * transition),
    }


def network_bytes(cfg: TrainConfig) -> dict[str, int]:
    """The networks as their configs size them (float32: weights, target copies, gradients and Adam's
    two moments, 5 copies), and one pixel batch's CNN activations (forward and backward): what
    agent.actor.hidden=[60000,60000] or agent.actor.conv_channels=100000 ask for before any allocation."""
    a, vector, state, actions = cfg.agent, 16, 32, 2  # upper bounds of the vectors' widths
    features = 0
    conv = 0
    if cfg.obs.images:
        side = max((cfg.obs.size - a.actor.kernel) // a.actor.stride + 1, 0)
        cells = side // a.actor.pool
        features = a.actor.conv_channels * cells * cells
        conv = a.batch_size * a.actor.conv_channels * side * side * 4 * 3  # output, its gradient, the pooling

    def mlp(width: int, hidden, out: int) -> int:
        sizes = [width, *hidden, out]
        return sum(i * o + o for i, o in zip(sizes, sizes[1:]))

    kernels = a.actor.conv_channels * cfg.obs.channels * a.actor.kernel**2
    actor = mlp(vector + features, a.actor.hidden, actions) + kernels
    critics = 1 if a.algorithm == "ddpg" else 2  # TD3 and SAC learn two
    critic = critics * mlp(state + actions, a.critic.hidden, 1)
    return {
        "actor network, targets and Adam (agent.actor.hidden or agent.actor.conv_channels)": 5 * 4 * actor,
        "critic networks, targets and Adam (agent.critic.hidden)": 5 * 4 * critic,
        "CNN activations of an update (agent.batch_size or agent.actor.conv_channels)": conv,
    }


EVAL_BYTES_PER_CASE_STEP = 1024
"""What an evaluation holds per case and action step: its rollout's records, the long trajectory
table and its CSV and parquet copies (~860 B measured on a 36-target grid of 6,000 s, rounded up)."""


def check_eval(cfg: EvalConfig | DictConfig, run_dir: Path | None = None) -> None:
    """Refuse an evaluation whose records would not fit in this machine's memory (the suite's cases x
    its action steps, e.g. `eval.step_deg=0.1 eval.duration_s=86400`: 3,600 fish for a day), before
    its folder is written; a value the schema refuses is left to the job, as `check_train` does."""
    if not isinstance(cfg, EvalConfig):
        try:
            cfg = typed(cfg, "evaluate")
        except ConfigError:
            return
    steps = int(cfg.eval.duration_s / cfg.sim.t_a) + 1
    need = cfg.eval.cases() * steps * EVAL_BYTES_PER_CASE_STEP
    check_memory({"the rollout's records (eval.duration_s or the suite's cases)": need}, "fishrl-eval")


def check_teachers(cfg: TrainConfig) -> None:
    """`distill.teacher` and `distill.hold_teacher` must be policy checkpoints (a check that the file
    exists let `distill.teacher=/etc/passwd` fail after the run folder was made). ConfigError naming
    the key; reads the files only when distillation is asked for."""
    paths = {k: getattr(cfg.distill, k) for k in ("teacher", "hold_teacher") if getattr(cfg.distill, k)}
    if not paths:
        return
    from fishrl.agents.checkpoint import POLICY_FORMAT, safe_load

    for key, path in paths.items():
        if not Path(path).is_file():
            raise ConfigError(
                f"distill.{key} = {path!r} is not a file; give an obs=state policy checkpoint, e.g. "
                "docs/runs/yaw_hold_l1_stronger_seed0/checkpoints/policy_best.pt."
            )
        try:
            safe_load(path, POLICY_FORMAT)
        except CheckpointError as err:
            raise ConfigError(f"distill.{key} = {path!r}: {err}") from None


def check_objective(cfg: TrainConfig) -> None:
    """An Optuna sweep minimises what each job returns, the best validation's score; with validation
    off every trial would train and then return NaN, which Optuna refuses. ConfigError before that."""
    try:
        from hydra.core.hydra_config import HydraConfig

        sweeper = str(HydraConfig.get().sweeper.get("_target_", ""))
    except (ImportError, ValueError):  # not a Hydra job
        return
    if "optuna" in sweeper.lower() and not cfg.validation.interval_frames:
        raise ConfigError(
            "an Optuna sweep minimises each trial's best validation score, and validation.interval_frames = 0 "
            "validates nothing: set validation.interval_frames (e.g. validation.interval_frames=48 "
            "validation.duration_s=10 for a quick try on experiment=debug)."
        )


def check_resumable(cfg: TrainConfig, run_dir: Path) -> None:
    """Refuse `cfg.resume` before the run folder is touched: every checkpoint generation unreadable,
    counters that are not counts, another model (obs, networks, algorithm, learner), or another
    problem (`TrainConfig.problem`: fish, simulation, reward, obs, task, episodes) than the checkpoint's."""
    if not cfg.resume:
        return
    from fishrl.run.checkpoint import check_state, load_resume_state

    loaded = load_resume_state(cfg.resume, run_dir)
    if loaded is None:  # resume=auto with no checkpoint yet: a fresh start
        return
    state, path = loaded
    try:
        check_state(state, path, run_signature(cfg), cfg.problem())
    except (KeyError, TypeError, ValueError) as err:  # as the restore names a torn state
        raise CheckpointError(f"{path} has the training-state format tag but not its contents ({err!r}).") from None


def run_signature(cfg: TrainConfig) -> dict:
    """The model a run trains, which its checkpoints record (`run.checkpoint.model_signature`)."""
    from fishrl.run.checkpoint import model_signature

    return model_signature(cfg.obs, cfg.agent, cfg.distill)
