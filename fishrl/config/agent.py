"""The learner's schemas (config group `agent`): networks, exploration, DDPG / TD3 / SAC settings."""

from __future__ import annotations

from dataclasses import dataclass, field

from fishrl.config.checks import _finite
from fishrl.errors import ConfigError

CRITIC_INPUTS = ("state", "observation")
ALGORITHMS = ("ddpg", "td3", "sac")
NOISE_PROCESSES = ("ou", "gaussian")
LOSS_FUNCTIONS = ("l1", "l2", "smooth_l1")  # TorchRL's distance_loss


@dataclass
class ActorConfig:
    conv_channels: int = 8
    """Filters of the 8x8 convolution."""
    kernel: int = 8
    """Side of the convolution's square kernel (pixels; Table 1: 8)."""
    stride: int = 2
    """Stride of the convolution (pixels; Table 1: 2)."""
    pool: int = 4
    """Max-pooling window after the convolution."""
    hidden: list[int] = field(default_factory=lambda: [300, 400])
    """Widths of the actor's fully connected layers before the action (Table 1: 300, 400)."""

    def __post_init__(self) -> None:  # a crafted checkpoint's actor too (PolicySpec builds one)
        _require_layer_sizes("agent.actor.hidden", self.hidden)
        for key in ("conv_channels", "kernel", "stride", "pool"):
            value = getattr(self, key)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ConfigError(f"agent.actor.{key} = {value!r} must be an integer >= 1.")


def cnn_cells(image_size: int, actor: ActorConfig) -> int:
    """Cells per side of the actor's CNN output: ((size - kernel) // stride + 1) // pool; below 1
    the image is too small for the kernel, stride and pool (ConfigError, naming the keys)."""
    cells = ((image_size - actor.kernel) // actor.stride + 1) // actor.pool
    if cells < 1:
        raise ConfigError(
            f"obs.size = {image_size} is too small for the actor's agent.actor.kernel = {actor.kernel}, stride "
            f"{actor.stride} and pool {actor.pool}: raise obs.size or lower agent.actor.kernel/stride/pool."
        )
    return cells


def _require_layer_sizes(key: str, hidden) -> None:
    if not all(isinstance(h, int) and not isinstance(h, bool) and h >= 1 for h in hidden):
        raise ConfigError(f"{key} = {list(hidden)} must be layer sizes, integers >= 1.")


@dataclass
class CriticConfig:
    hidden: list[int] = field(default_factory=lambda: [300, 400])
    """Widths of the critic's fully connected layers (Table 1: 300, 400)."""
    input: str = "state"
    """'state' (privileged physical state, default) or 'observation' (the actor's vector)."""

    def __post_init__(self) -> None:
        _require_layer_sizes("agent.critic.hidden", self.hidden)


@dataclass
class ExplorationConfig:
    """Noise on the deterministic actor's action, in volts (DDPG, TD3; SAC samples its own policy)."""

    process: str = "ou"
    """'ou' (Ornstein-Uhlenbeck, TorchRL's OrnsteinUhlenbeckProcessModule: the paper's) or
    'gaussian' (independent per step, TorchRL's AdditiveGaussianModule: TD3's)."""
    variance: float = 0.8
    """sigma^2 of the noise (Table 1's 'actor noise variance', V^2): sigma = sqrt(variance)."""
    theta: float = 0.15
    """Mean attraction per unit time."""
    dt: float = 1.0
    """OU time step per action step (1: sigma is the per-step standard deviation)."""
    eps_init: float = 1.0
    """Scale of the noise at the first frame (a share of sigma)."""
    eps_end: float = 1.0
    """Noise scale annealed linearly from eps_init to eps_end over annealing_frames (1.0: none)."""
    annealing_frames: int = 1
    """Env frames over which the noise scale falls from eps_init to eps_end."""


@dataclass
class TD3Config:
    """TD3's own settings (agent=td3; TorchRL's TD3Loss). Noise in volts: TorchRL's defaults
    (0.2 and 0.5 of a +-1 action) scaled to +-V_max = 25 V."""

    policy_noise: float = 5.0
    """Standard deviation of the noise on the target policy's action (target policy smoothing)."""
    noise_clip: float = 12.5
    """That noise is clipped to +-noise_clip."""
    policy_delay: int = 2
    """The actor and the targets are updated every policy_delay critic updates."""


@dataclass
class SACConfig:
    """SAC's own settings (agent=sac; TorchRL's SACLoss, the v2 loss without a value network)."""

    alpha_init: float = 1.0
    """Initial entropy coefficient."""
    fixed_alpha: bool = False
    """Keep alpha at alpha_init instead of tuning it to the target entropy."""
    target_entropy: float | None = None
    """Target entropy (nats, of the action in volts); None: TorchRL's 'auto', -dim(action) = -2."""
    lr_alpha: float = 3.0e-4
    """Adam's step size for SAC's entropy coefficient."""


MAX_N_STEPS = 100  # a target summing more rewards than an episode of the paper's (300 s / 0.5 s = 600) is rare


@dataclass
class AgentConfig:
    """Hyper-parameters (Table 1) and networks (config group `agent`)."""

    algorithm: str = "ddpg"
    """'ddpg' (the paper's), 'td3' or 'sac': which TorchRL loss (config group agent=ddpg|td3|sac)."""
    actor: ActorConfig = field(default_factory=ActorConfig)
    critic: CriticConfig = field(default_factory=CriticConfig)
    exploration: ExplorationConfig = field(default_factory=ExplorationConfig)
    gamma: float = 0.99
    """Discount per action step (0.5 s; Table 1: 0.99, a ~50 s horizon)."""
    tau: float = 0.001
    """Target smoothing factor zeta (SoftUpdate tau)."""
    lr_actor: float = 1.0e-4
    """Adam's step size for the actor (Table 1: 1e-4)."""
    lr_critic: float = 1.0e-3
    """Adam's step size for the critic (Table 1: 1e-3)."""
    lr_end: float = 1.0
    """The actor's and critic's learning rates at the end of `lr_annealing_frames`, as a share of
    lr_actor and lr_critic: they fall linearly from 1 to it (1.0: constant, the paper's)."""
    lr_annealing_frames: int = 1_000_000
    """Env frames over which both learning rates fall to lr_end of their values."""
    batch_size: int = 128
    """Transitions per gradient update, drawn uniformly from the replay buffer."""
    utd_ratio: float = 1.0
    """Gradient updates per collected env step (the paper: one per action step)."""
    n_steps: int = 1
    """n-step returns: a transition's critic target sums its next n rewards (discounted) and then
    bootstraps with gamma^n (TorchRL's MultiStep on each collected batch; fewer steps where the
    episode or the batch ends). 1: the paper's one-step target."""
    loss_function: str = "l2"
    """The critic's TD loss: 'l2' (the paper's mean squared error), 'l1' or 'smooth_l1'."""
    reward_scale: float = 1.0
    """Multiplies rewards inside the loss only (the logged reward is Eq 22 as is)."""
    weight_decay: float = 0.0
    """Adam's weight decay on both networks (0: none, as Table 1)."""
    compile: bool = False
    """torch.compile the whole update into one graph (~5x updates/s for 64 x 64 nets, ~30 s to compile)."""
    td3: TD3Config = field(default_factory=TD3Config)
    sac: SACConfig = field(default_factory=SACConfig)

    def __post_init__(self) -> None:
        if self.algorithm not in ALGORITHMS:
            raise ConfigError(
                f"agent.algorithm = {self.algorithm!r} is unknown; choose one of {ALGORITHMS} (agent=...)"
            )
        if self.critic.input not in CRITIC_INPUTS:
            raise ConfigError(f"agent.critic.input = {self.critic.input!r} is unknown; choose one of {CRITIC_INPUTS}.")
        for key in ("lr_actor", "lr_critic", "tau", "batch_size", "reward_scale", "utd_ratio"):
            value = getattr(self, key)
            if not (_finite(value) and value > 0):
                raise ConfigError(f"agent.{key} = {value!r} must be a finite number > 0.")
        for key in ("lr_actor", "lr_critic"):
            if getattr(self, key) > 1:
                raise ConfigError(
                    f"agent.{key} = {getattr(self, key)!r} must be <= 1 (Adam's step size; the paper's is 1e-4)."
                )
        if not self.tau <= 1:
            raise ConfigError(f"agent.tau = {self.tau} must be in (0, 1] (the share of the online network per update).")
        if not 0 < self.gamma <= 1:
            raise ConfigError(f"agent.gamma = {self.gamma} must be in (0, 1].")
        if not (_finite(self.lr_end) and 0 <= self.lr_end <= 1):
            raise ConfigError(f"agent.lr_end = {self.lr_end!r} must be in [0, 1] (the learning rates' final share).")
        if self.lr_annealing_frames < 1:
            raise ConfigError(f"agent.lr_annealing_frames = {self.lr_annealing_frames} must be >= 1.")
        if not 1 <= self.n_steps <= MAX_N_STEPS:
            raise ConfigError(
                f"agent.n_steps = {self.n_steps} must be an integer in [1, {MAX_N_STEPS}] (1: one-step targets)."
            )
        if not (_finite(self.weight_decay) and self.weight_decay >= 0):
            raise ConfigError(f"agent.weight_decay = {self.weight_decay!r} must be a finite number >= 0.")
        if self.loss_function not in LOSS_FUNCTIONS:
            raise ConfigError(
                f"agent.loss_function = {self.loss_function!r} is unknown; choose one of {LOSS_FUNCTIONS}."
            )
        ex = self.exploration
        for key in ("variance", "theta", "dt", "eps_init", "eps_end"):
            value = getattr(ex, key)
            if not (_finite(value) and value >= 0):
                raise ConfigError(f"agent.exploration.{key} = {value!r} must be a finite number >= 0.")
        if ex.annealing_frames < 1:
            raise ConfigError(f"agent.exploration.annealing_frames = {ex.annealing_frames} must be >= 1.")
        if ex.process not in NOISE_PROCESSES:
            raise ConfigError(f"agent.exploration.process = {ex.process!r} is unknown; choose one of {NOISE_PROCESSES}")
        if ex.process == "gaussian" and ex.eps_end > ex.eps_init:
            raise ConfigError(
                f"agent.exploration.eps_end = {ex.eps_end} > eps_init = {ex.eps_init}: Gaussian noise can only "
                "anneal downwards (TorchRL's AdditiveGaussianModule); lower eps_end."
            )
        td3 = self.td3
        for key in ("policy_noise", "noise_clip"):
            if not (_finite(getattr(td3, key)) and getattr(td3, key) >= 0):
                raise ConfigError(f"agent.td3.{key} = {getattr(td3, key)!r} must be a finite number >= 0 (volts).")
        if td3.policy_delay < 1:
            raise ConfigError(f"agent.td3.policy_delay = {td3.policy_delay} must be >= 1.")
        sac = self.sac
        for key in ("alpha_init", "lr_alpha"):
            if not (_finite(getattr(sac, key)) and getattr(sac, key) > 0):
                raise ConfigError(f"agent.sac.{key} = {getattr(sac, key)!r} must be a finite number > 0.")
        if sac.target_entropy is not None and not _finite(sac.target_entropy):
            raise ConfigError(f"agent.sac.target_entropy = {sac.target_entropy!r} must be finite, or null for 'auto'.")
