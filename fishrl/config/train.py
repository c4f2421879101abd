"""`fishrl-train`'s top-level schema and the training loop's groups (collector, buffer, logger,
checkpoint, validation, distill), and the problem record a resume must match (`TrainConfig.problem`).

Long because `TrainConfig` checks values across its groups (the buffer against the batch, n-step
returns against the collected batch, the image against the network), and those checks need every
group's schema beside it. Values only: what a machine has (its GPU, its memory) is checked by
`fishrl.run.preflight.check_machine` where the run is to run, so a GPU run's config builds anywhere."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from typing import Any

from omegaconf import MISSING

from fishrl.config.agent import AgentConfig, cnn_cells
from fishrl.config.checks import MAX_SEED, MAX_TORCH_THREADS, _finite, _require_numbers, _require_poses
from fishrl.config.machine import DEVICES
from fishrl.config.observation import EnvConfig, ObsConfig, RewardConfig, check_fish_drawn
from fishrl.config.physics import FishParams, SimConfig
from fishrl.config.task import TaskConfig
from fishrl.errors import ConfigError

STORAGES = ("memory", "memmap")
LOGGER_BACKENDS = ("csv", "tensorboard", "mlflow", "wandb", "none")
WANDB_MODES = ("offline", "online", "disabled")


@dataclass
class CollectorConfig:
    frames_per_batch: int = 64
    """Env frames per collector iteration (a multiple of env.num_envs)."""
    total_frames: int = 100_000
    """Env frames to train for (a frame is one fish's action step); collected in whole batches."""
    init_random_frames: int = 1_000
    """Uniformly random actions before learning starts (and no updates until then)."""
    total_episodes: int | None = None
    """Also stop once this many episodes have ended (the paper: 5000); None: frames only."""

    def __post_init__(self) -> None:
        if self.frames_per_batch < 1 or self.total_frames < 1:
            raise ConfigError("collector.frames_per_batch and collector.total_frames must be >= 1.")
        if self.init_random_frames < 0 or (self.total_episodes is not None and self.total_episodes < 1):
            raise ConfigError(
                f"collector.init_random_frames = {self.init_random_frames} must be >= 0 and collector.total_episodes = "
                f"{self.total_episodes} >= 1 (or null)."
            )

    def check_fits(self, num_envs: int) -> None:
        """A batch must hold whole steps of the batched env."""
        if self.frames_per_batch % num_envs:
            raise ConfigError(
                f"collector.frames_per_batch = {self.frames_per_batch} is not a multiple of env.num_envs = {num_envs}."
            )


@dataclass
class BufferConfig:
    size: int = 1_000_000
    """Transitions the replay buffer holds; the oldest are overwritten (Table 1: 1e6)."""
    storage: str = "memory"
    """'memory' (LazyTensorStorage) or 'memmap' (LazyMemmapStorage on disk, for image buffers
    larger than RAM: 32.8 KB per pixel transition, so 1,000,000 need ~33 GB)."""
    scratch_dir: str | None = None
    """Where memmap storage lives (default: <run_dir>/buffer)."""
    checkpoint: bool = True
    """Save the buffer's contents with each training checkpoint (memory storage only; memmap
    storage is already on disk). False: a resumed run refills it from scratch."""
    frames_once: bool = True
    """Pixel observations in memory storage: store each image once (`fishrl/replay.py`), not
    once as a step's image and again as the step before's next image. False: TorchRL's storage
    keeps both (twice the images' RAM). Memmap storage always keeps both."""

    def __post_init__(self) -> None:
        if self.storage not in STORAGES:
            raise ConfigError(f"buffer.storage = {self.storage!r} is unknown; choose one of {STORAGES}.")
        if self.size < 1:
            raise ConfigError(f"buffer.size = {self.size} must be >= 1.")


@dataclass
class LoggerConfig:
    backend: str = "csv"
    """Where metrics go besides metrics.csv: csv (only), tensorboard, mlflow, wandb or none."""
    project: str = "fishrl"
    """The tracker's project (TensorBoard folder, MLflow experiment, W&B project)."""
    interval_frames: int = 1000
    """Log every this many env frames."""
    plot_interval_s: float = 60.0
    """Redraw learning_curve.png at a logged row at most this often (s of wall time), and always at
    the end: matplotlib takes ~1 s a drawing, which a row every few frames would spend again and
    again (a debug run spent 80 % of its time drawing). 0: at every row."""
    mlflow_uri: str | None = None
    """MLflow tracking URI; default: one SQLite store, outputs/mlflow.db under the working directory,
    for every run and sweep started there (runs named <experiment>_seed<seed>, tagged with both)."""
    wandb_mode: str = "offline"
    """W&B's mode: 'offline' (files only, synced later with `wandb sync`), 'online' or 'disabled'."""

    def __post_init__(self) -> None:
        if self.interval_frames < 1:
            raise ConfigError(f"logger.interval_frames = {self.interval_frames} must be >= 1 env frames.")
        if not (_finite(self.plot_interval_s) and self.plot_interval_s >= 0):
            raise ConfigError(f"logger.plot_interval_s = {self.plot_interval_s!r} must be a finite number >= 0 (s).")
        if self.backend not in LOGGER_BACKENDS:
            raise ConfigError(f"logger.backend = {self.backend!r} is unknown; choose one of {LOGGER_BACKENDS}.")
        if self.wandb_mode not in WANDB_MODES:
            raise ConfigError(f"logger.wandb_mode = {self.wandb_mode!r} is unknown; choose one of {WANDB_MODES}.")


@dataclass
class CheckpointConfig:
    interval_frames: int = 10_000
    """Write policy.pt and training_state.pt every this many env frames (and at the end)."""

    def __post_init__(self) -> None:
        if self.interval_frames < 1:
            raise ConfigError(f"checkpoint.interval_frames = {self.interval_frames} must be >= 1 env frames.")


@dataclass
class ClusterConfig:
    """What a run asks of a cluster (config group `cluster`), which `hydra/launcher=slurm` turns into
    its job's resources beside `cpus_per_task = torch_threads` (conf/hydra/launcher/slurm.yaml)."""

    time_limit_min: int = 60
    """The job's time limit (SLURM's --time, in minutes); SLURM signals the job 120 s before it and
    submitit submits it again (the launcher's max_num_timeout), to resume from its checkpoint."""
    mem_gb: int = 4
    """Memory asked per job (GB); set it from the preflight's estimate of the run (its refusal
    message names the need: a buffer of images needs far more than a state run)."""
    array_parallelism: int = 16
    """How many of a sweep's jobs may run at once (the SLURM array's %N)."""

    def __post_init__(self) -> None:
        for name in ("time_limit_min", "mem_gb", "array_parallelism"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ConfigError(f"cluster.{name} = {value!r} must be a whole number >= 1.")


@dataclass
class DistillConfig:
    """Privileged-teacher distillation (config group `distill`, fishrl/distill.py): with `teacher`
    set, `fishrl-train` trains the actor by DAgger on a shipped obs=state policy's actions instead
    of by `agent.algorithm` (the fast pixel route; docs/reproduction.md, "A pixel policy in minutes")."""

    teacher: str | None = None
    """An obs=state policy checkpoint (policy_best.pt) whose actions label every visited step;
    None: reinforcement learning (agent.algorithm)."""
    hold_teacher: str | None = None
    """With task.speed_command: an obs=state policy trained on one v* (e.g. the hold preset's) that
    labels the steps of hold episodes, shown the v* it was trained on (its run's config.yaml);
    `teacher` then labels the go episodes only. None: `teacher` labels every step."""
    iterations: int = 10
    """DAgger rounds: collect, relabel, aggregate, fit, validate (each validates and checkpoints)."""
    frames_per_iteration: int = 8192
    """Env frames collected per round (over env.num_envs fish)."""
    updates_per_iteration: int = 1000
    """Adam steps per round on draws from everything aggregated so far."""
    batch_size: int = 128
    """Labelled frames per Adam step."""
    lr: float = 1.0e-3
    """Adam's step size for the student at the first step."""
    lr_end: float = 1.0
    """The learning rate at the last step, as a share of `lr`: it falls linearly over the run's
    iterations x updates_per_iteration steps (1: constant)."""
    beta_start: float = 1.0
    """Probability that a step's action is the teacher's in round 0 (DAgger's beta; 1: round 0 is
    plain behaviour cloning); the student acts otherwise."""
    beta_decay: float = 0.5
    """beta is multiplied by this after every round (0: the student alone from round 1)."""
    action_noise: float = 0.0
    """Std (V) of Gaussian noise on every executed action, so the data also covers small
    recoveries (DART); the labels stay the teacher's noise-free actions."""
    dataset_size: int = 200_000
    """Frames kept (the oldest rounds are dropped first): ~16 KB each with 128 x 128 images."""
    hold_weight: float = 1.0
    """Weight of the action error at steps whose abs(theta_e) is within `hold_deg` (1: a plain
    mean). The turns' large errors dominate a plain mean, and a hold needs the student's actions
    exact near the target."""
    hold_deg: float = 10.0
    """The band (deg of abs(theta_e)) in which `hold_weight` applies."""
    average: float = 0.0
    """Decay of an exponential moving average of the student's weights, updated after every Adam
    step (Polyak averaging): the average is the student that acts, is validated and is saved, and
    Adam steps a copy. Why: a round's student differs from the next by the last steps' noise,
    which the average smooths; 0.999 averages about the last 1,000 steps. 0: off (the student is
    Adam's own weights). A resume may switch it on: the copy then starts from the student."""
    aux_weight: float = 0.0
    """Weight of an auxiliary loss beside the action error: a linear head on the CNN's features
    predicts the joint angles and rates the image draws (psi1, psi1_dot, psi2, psi2_dot, each in
    units of its spread in the first round), so the encoder learns to read them. The head only
    exists during training; the saved policy is the paper's actor. 0: off. Needs obs=pixels."""

    def __post_init__(self) -> None:
        for key in ("iterations", "frames_per_iteration", "updates_per_iteration", "batch_size", "dataset_size"):
            value = getattr(self, key)
            if not (isinstance(value, int) and value >= 1):
                raise ConfigError(f"distill.{key} = {value!r} must be an integer >= 1.")
        if not (_finite(self.lr) and self.lr > 0):
            raise ConfigError(f"distill.lr = {self.lr!r} must be a finite number > 0.")
        for key in ("beta_start", "beta_decay", "lr_end"):
            value = getattr(self, key)
            if not (_finite(value) and 0.0 <= value <= 1.0):
                raise ConfigError(f"distill.{key} = {value!r} must be in [0, 1].")
        if not (_finite(self.action_noise) and self.action_noise >= 0):
            raise ConfigError(f"distill.action_noise = {self.action_noise!r} must be a finite number >= 0 (V).")
        if not (_finite(self.hold_weight) and self.hold_weight > 0):
            raise ConfigError(f"distill.hold_weight = {self.hold_weight!r} must be a finite number > 0 (1: plain MSE).")
        if not (_finite(self.hold_deg) and 0 < self.hold_deg <= 180):
            raise ConfigError(f"distill.hold_deg = {self.hold_deg!r} must be in (0, 180] (deg).")
        if not (_finite(self.average) and 0.0 <= self.average < 1.0):
            raise ConfigError(f"distill.average = {self.average!r} must be in [0, 1) (0: off; 0.999: ~1,000 steps).")
        if not (_finite(self.aux_weight) and self.aux_weight >= 0):
            raise ConfigError(f"distill.aux_weight = {self.aux_weight!r} must be a finite number >= 0 (0: off).")
        if self.dataset_size < self.frames_per_iteration:
            raise ConfigError(
                f"distill.dataset_size = {self.dataset_size} is smaller than one round "
                f"(distill.frames_per_iteration = {self.frames_per_iteration}): raise it."
            )
        if self.hold_teacher is not None and self.teacher is None:
            raise ConfigError(
                "distill.hold_teacher labels the hold episodes and distill.teacher the go episodes: set "
                "distill.teacher too (a policy trained on task.speed_command), or drop distill.hold_teacher."
            )


VALIDATION_SUITES = ("yaw_grid", "paths", "agent")
VALIDATION_SCORES = ("mean_abs_error", "hold", "hold_swing")


@dataclass
class ValidationConfig:
    """A deterministic suite with the current actor during training (a yaw grid, or with
    `suite=paths` a waypoint square and line starts): eval/* metrics, and the best policy so far
    (`validation_score`: the lowest average abs(theta_e), or the most waypoints then the tightest
    line) kept as checkpoints/policy_best.pt (DDPG's policy can get worse late in a run; policy.pt
    stays the last one)."""

    interval_frames: int = 0
    """Every this many env frames once updates have begun; 0: never."""
    step_deg: float = 10.0
    """Spacing of the validation grid's targets (deg): 10 gives 36 targets, one fish each."""
    offset_deg: float = 5.0
    """Shift of the grid. 5 puts its targets (-175, ..., 175) between the test grid's (-170, ...,
    180; fishrl-eval eval=yaw_grid), so choosing the best policy never looks at the test targets."""
    duration_s: float = 60.0
    """Seconds each validation fish swims (the test grid's 60)."""
    score: str = "mean_abs_error"
    """How the yaw grid ranks policies (`validation_score`): `mean_abs_error`, abs(theta_e) averaged
    over targets and the whole run (reach and hold in one number, dominated by the turn), or
    `hold`, the largest abs(theta_e) in each target's last 30 s averaged over targets (what the
    paper's "within +-5 deg" asks of a held heading), or `hold_swing`, that plus the median swing
    after settling (both errors the hold targets bound)."""
    suite: str = "yaw_grid"
    """What "best" means: `yaw_grid` (the grid above: reach and hold) or `paths` (a waypoint square
    and line starts that differ from fishrl-eval's, `validation_score`: waypoints visited in
    order plus line convergence), for policies trained to follow paths, or `agent` (both: the
    grid's hold and the paths' visits and line, each scored in [0, 1] and summed), for one policy
    that turns, holds and follows paths (experiment=agent)."""
    waypoints: list[list[float]] = field(default_factory=lambda: [[22.6, 0.0], [0.0, 22.6], [-22.6, 0.0], [0.0, -22.6]])
    """`paths`: the validation square (the test's, turned 45 deg)."""
    waypoint_starts: list[list[float]] = field(
        default_factory=lambda: [[0.0, 0.0, 90.0], [0.0, 0.0, -135.0], [5.0, -5.0, 0.0], [-5.0, 5.0, 180.0]]
    )
    """`paths`: start poses [x, y, theta (deg)] for the square, one fish each (a visit within 1 cm
    is hit or miss; several starts make the score less so). The test starts at the origin, heading 0."""
    waypoints_duration_s: float = 600.0
    """`paths`, `agent`: seconds each waypoint start swims."""
    line_poses: list[list[float]] = field(
        default_factory=lambda: [[0.0, 7.0, 45.0], [0.0, -7.0, -45.0], [0.0, 4.0, 180.0], [0.0, -8.0, -90.0]]
    )
    """`paths`: start poses [x, y, theta (deg)] on the x-axis line (the test's are other poses)."""
    line_duration_s: float = 300.0
    """`paths`, `agent`: seconds each line start swims."""
    line_tolerance_cm: float = 0.0
    """`paths`, `agent`: a worst final abs(CTE) within this scores as a converged line (1), falling
    to 0 at 10 cm; 0: 1 - CTE / 10 cm, every millimetre counts (`validation_score`)."""
    keep_each: bool = False
    """Also keep every validated actor, not only the best, as checkpoints/validated/policy_<frames>.pt
    (its validation summary in the meta), so any of them can be scored later, e.g. on the test grid
    (`fishrl-eval policy=...`, or every round at once: sweeps/score_rounds.py): which validation picks
    the policy that tests best. One actor each (2 MB for hold_pixels_distilled's, 20 a run)."""

    def __post_init__(self) -> None:
        if self.interval_frames < 0 or not self.step_deg > 0 or not self.duration_s > 0:
            raise ConfigError(
                "validation.interval_frames must be >= 0 (0: off), validation.step_deg and validation.duration_s > 0."
            )
        if self.suite not in VALIDATION_SUITES:
            raise ConfigError(f"validation.suite = {self.suite!r}; choose one of {list(VALIDATION_SUITES)}.")
        if self.score not in VALIDATION_SCORES:
            raise ConfigError(f"validation.score = {self.score!r}; choose one of {list(VALIDATION_SCORES)}.")
        if not (self.waypoints_duration_s > 0 and self.line_duration_s > 0):
            raise ConfigError("validation.waypoints_duration_s and validation.line_duration_s must be > 0 s.")
        for key in ("offset_deg", "step_deg", "duration_s", "waypoints_duration_s", "line_duration_s"):
            _require_numbers(f"validation.{key}", getattr(self, key))
        for key in ("duration_s", "waypoints_duration_s", "line_duration_s"):  # as eval.duration_s is
            if getattr(self, key) > MAX_EVAL_S:
                raise ConfigError(
                    f"validation.{key} = {getattr(self, key):g} must be <= {MAX_EVAL_S:g} s (a day of swimming)."
                )
        if not (_finite(self.line_tolerance_cm) and 0.0 <= self.line_tolerance_cm < 10.0):
            raise ConfigError(
                f"validation.line_tolerance_cm = {self.line_tolerance_cm!r} must be in [0, 10) cm (0: every mm counts)."
            )
        if self.suite in ("paths", "agent"):
            if not self.waypoints or any(len(w) != 2 for w in self.waypoints):
                raise ConfigError(f"validation.waypoints = {self.waypoints} must be a non-empty list of [x, y] in cm.")
            _require_numbers("validation.waypoints", self.waypoints)
            _require_poses("validation.waypoint_starts", self.waypoint_starts)
            _require_poses("validation.line_poses", self.line_poses)


@dataclass
class TrainConfig:
    """`fishrl-train` (conf/train.yaml): every group, and the run's own settings."""

    fish: FishParams = field(default_factory=FishParams)
    sim: SimConfig = field(default_factory=SimConfig)
    task: Any = MISSING
    """One of TASK_SCHEMAS; conf/task/<name>.yaml names its schema."""
    reward: RewardConfig = field(default_factory=RewardConfig)
    obs: ObsConfig = field(default_factory=ObsConfig)
    env: EnvConfig = field(default_factory=EnvConfig)
    agent: AgentConfig = field(default_factory=AgentConfig)
    collector: CollectorConfig = field(default_factory=CollectorConfig)
    buffer: BufferConfig = field(default_factory=BufferConfig)
    logger: LoggerConfig = field(default_factory=LoggerConfig)
    checkpoint: CheckpointConfig = field(default_factory=CheckpointConfig)
    cluster: ClusterConfig = field(default_factory=ClusterConfig)
    validation: ValidationConfig = field(default_factory=ValidationConfig)
    distill: DistillConfig = field(default_factory=DistillConfig)
    name: str = "fishrl"
    """Experiment name in the trackers."""
    seed: int = 0
    """Seeds torch, numpy, Python, the env and the collector; a run is reproducible on the same machine."""
    torch_threads: int = 1
    """On 2-core machines one thread per process is often several times faster."""
    skip_completed: bool = True
    """A multirun job whose status.json says complete is not run again."""
    progress_bar: bool = True
    """A tqdm bar of frames (or rounds) with the frame rate and the last episode reward."""
    resume: str | None = None
    """auto (latest good checkpoint in the run folder) | a run directory | a training_state.pt."""
    device: str = "cpu"
    """Where the networks, the replay buffer and the update run: cpu | cuda | auto (cuda when
    present). The physics and rendering stay on the CPU; images cross as uint8."""

    def problem(self) -> dict:
        """What a run learns to solve, which a resume must not change: the fish and its simulation, the
        reward, what the policy sees, the task and the episodes (their length and randomisation). A
        checkpoint records it (`problem`) so that a resume with other values is refused (the buffer
        would mix rewards, and config.yaml and card.json would describe the whole run so)."""
        problem = {k: asdict(getattr(self, k)) for k in ("fish", "sim", "reward", "obs", "task")}
        problem["env"] = {"t_total": self.env.t_total, "randomize": dict(self.env.randomize)}
        return json.loads(json.dumps(problem))

    def env_groups(self) -> dict[str, Any]:
        """The groups the training env is built from: `collect.make_train_env(**cfg.env_groups())`."""
        return {
            "fish": self.fish,
            "sim": self.sim,
            "task": self.task,
            "reward": self.reward,
            "obs": self.obs,
            "env": self.env,
        }

    def __post_init__(self) -> None:
        if self.device not in DEVICES and not self.device.startswith("cuda:"):
            raise ConfigError(f"device = {self.device!r} is unknown; choose one of {DEVICES} (or cuda:N).")
        if self.device.startswith("cuda"):  # whether this machine has the GPU: fishrl.run.preflight.check_machine
            if self.distill.teacher is not None:
                raise ConfigError(
                    f"device = {self.device!r} with distill.teacher: distillation runs on the CPU (its student, "
                    "teacher and data set are not moved to a GPU); set device=cpu or device=auto."
                )
        if not isinstance(self.task, TaskConfig):
            raise ConfigError(f"task = {self.task!r} must be a task config; choose task=yaw|waypoints|line.")
        if self.obs.images:
            check_fish_drawn(self.obs.render, self.fish.l1, self.fish.l2, self.fish.l3)
            cnn_cells(self.obs.size, self.agent.actor)  # agent.actor.kernel=1000: refused now, not in the net
        if not 1 <= self.torch_threads <= MAX_TORCH_THREADS:
            raise ConfigError(f"torch_threads = {self.torch_threads!r} must be an integer in [1, {MAX_TORCH_THREADS}].")
        if self.seed < 0:
            raise ConfigError(f"seed = {self.seed} must be >= 0 (torch and numpy seeds are unsigned).")
        if self.seed > MAX_SEED:
            raise ConfigError(f"seed = {self.seed} must be <= {MAX_SEED} (torch's generator takes an int64).")
        if self.buffer.size < self.agent.batch_size:
            raise ConfigError(
                f"buffer.size = {self.buffer.size} is smaller than agent.batch_size = {self.agent.batch_size}: "
                "no update could ever run. Make the buffer larger."
            )
        self.collector.check_fits(self.env.num_envs)
        steps = self.collector.frames_per_batch // self.env.num_envs  # each fish's steps in a collected batch
        if self.agent.n_steps > steps:
            raise ConfigError(
                f"agent.n_steps = {self.agent.n_steps} sums rewards within a collected batch, which holds {steps} "
                f"steps of each fish (collector.frames_per_batch = {self.collector.frames_per_batch} over "
                f"env.num_envs = {self.env.num_envs}): raise collector.frames_per_batch to at least "
                f"{self.agent.n_steps * self.env.num_envs}."
            )
        never = _never_updates(self) if self.distill.teacher is None else None
        if never:  # it would end "complete" having learned nothing
            raise ConfigError(
                f"{never} (collector.total_frames = {self.collector.total_frames}, buffer.size = {self.buffer.size}): "
                "no update would ever run. Train for more frames, or lower agent.batch_size or "
                "collector.init_random_frames."
            )
        if self.distill.teacher is not None and self.distill.aux_weight > 0 and not self.obs.images:
            raise ConfigError(
                f"distill.aux_weight = {self.distill.aux_weight:g} trains a head on the CNN's features, and "
                f"obs={self.obs.mode} has no CNN: set obs=pixels (or camera) or distill.aux_weight=0."
            )
        command = getattr(self.task, "speed_command", None)
        if self.distill.hold_teacher is not None and not (command is not None and command.enabled):
            raise ConfigError(
                "distill.hold_teacher labels the hold episodes of task.speed_command, which is off: set "
                "task.speed_command.enabled=true (e.g. experiment=ablations/agent_commanded) or drop "
                "distill.hold_teacher."
            )
        if not self.validation.step_deg >= MIN_GRID_STEP_DEG:
            raise ConfigError(
                f"validation.step_deg = {self.validation.step_deg:g} gives {360 / self.validation.step_deg:.3g} "
                f"targets, one fish each; at least {MIN_GRID_STEP_DEG} deg (3,600 targets)."
            )


def _never_updates(cfg: TrainConfig) -> str | None:
    """Why a run's settings leave it without a single update (the buffer never holds a batch, or
    the random frames outlast the run), or None."""
    c = cfg.collector
    end = -(-c.total_frames // c.frames_per_batch) * c.frames_per_batch  # collected in whole batches
    if end < c.init_random_frames:
        return f"collector.init_random_frames = {c.init_random_frames} is more than the run's {end} frames"
    held = min(end, cfg.buffer.size)
    if held < cfg.agent.batch_size:
        return f"agent.batch_size = {cfg.agent.batch_size} is more than the {held} transitions the buffer ever holds"
    return None


def problem_changes(saved: dict, now: dict, prefix: str = "") -> list[str]:
    """The dotted keys where two `TrainConfig.problem` records differ, as `key: saved -> now`."""
    changes = []
    for key in sorted(set(saved) | set(now)):
        a, b = saved.get(key), now.get(key)
        if isinstance(a, dict) and isinstance(b, dict):
            changes += problem_changes(a, b, f"{prefix}{key}.")
        elif a != b:
            changes.append(f"{prefix}{key}: {a!r} -> {b!r}")
    return changes


MAX_EVAL_S = 86_400.0  # an evaluation is recorded step by step in RAM: a day of swimming is plenty
MIN_GRID_STEP_DEG = 0.1  # a grid finer than this (3,600 fish) is a typo: 1e-7 deg asked for 26.8 GiB
