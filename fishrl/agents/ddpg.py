"""The paper's DDPG agent from TorchRL parts (SPEC "Learning", Algorithm 1).

Actor: CNN on `pixels` (kernel 8x8, stride 2, ReLU, max pooling, flatten) concatenated with the
`observation` vector, then an MLP 300 x 400, tanh scaled to +-V_max (for `obs=state` the CNN is
dropped and the MLP reads the vector). Critic: MLP 300 x 400 on (critic input, action); by default
the critic input is the env's privileged `state` (the vector plus psi1, psi1_dot, psi2, psi2_dot),
not the image: the critic only exists during training, the joint angles and rates are exactly what
the image encodes (Eqs 19-21), and skipping a second CNN halves the cost of each update.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch
from tensordict.nn import TensorDictModule, TensorDictSequential
from torch import nn
from torchrl.modules import MLP, OrnsteinUhlenbeckProcessModule, ValueOperator
from torchrl.objectives import DDPGLoss, SoftUpdate, ValueEstimators

from fishrl.errors import ConfigError

CRITIC_INPUTS = ("state", "observation")


@dataclass
class ActorConfig:
    conv_channels: int = 8
    """Filters of the 8x8 convolution."""
    kernel: int = 8
    stride: int = 2
    pool: int = 4
    """Max-pooling window after the convolution."""
    hidden: list[int] = field(default_factory=lambda: [300, 400])


@dataclass
class CriticConfig:
    hidden: list[int] = field(default_factory=lambda: [300, 400])
    input: str = "state"
    """'state' (privileged physical state, default) or 'observation' (the actor's vector)."""


@dataclass
class ExplorationConfig:
    """Ornstein-Uhlenbeck noise on the action, in volts (TorchRL's OrnsteinUhlenbeckProcessModule)."""

    variance: float = 0.8
    """sigma^2 of the OU process (Table 1's 'actor noise variance', V^2): sigma = sqrt(variance)."""
    theta: float = 0.15
    """Mean attraction per unit time."""
    dt: float = 1.0
    """OU time step per action step (1: sigma is the per-step standard deviation)."""
    eps_init: float = 1.0
    eps_end: float = 1.0
    """Noise scale annealed linearly from eps_init to eps_end over annealing_frames (1.0: none)."""
    annealing_frames: int = 1


@dataclass
class AgentConfig:
    """Hyper-parameters (Table 1) and networks (config group `agent`)."""

    actor: ActorConfig = field(default_factory=ActorConfig)
    critic: CriticConfig = field(default_factory=CriticConfig)
    exploration: ExplorationConfig = field(default_factory=ExplorationConfig)
    gamma: float = 0.99
    tau: float = 0.001
    """Target smoothing factor zeta (SoftUpdate tau)."""
    lr_actor: float = 1.0e-4
    lr_critic: float = 1.0e-3
    batch_size: int = 128
    utd_ratio: float = 1.0
    """Gradient updates per collected env step (the paper: one per action step)."""
    loss_function: str = "l2"
    reward_scale: float = 1.0
    """Multiplies rewards inside the loss only (the logged reward is Eq 22 as is)."""
    weight_decay: float = 0.0
    compile: bool = False
    """torch.compile the whole update into one graph (~5x updates/s for 64 x 64 nets, ~30 s to compile)."""

    def __post_init__(self) -> None:
        if self.critic.input not in CRITIC_INPUTS:
            raise ConfigError(f"agent.critic.input = {self.critic.input!r} is unknown; choose one of {CRITIC_INPUTS}.")
        for key in ("lr_actor", "lr_critic", "tau", "batch_size", "reward_scale"):
            if not getattr(self, key) > 0:
                raise ConfigError(f"agent.{key} = {getattr(self, key)!r} must be > 0.")
        if not 0 < self.gamma <= 1:
            raise ConfigError(f"agent.gamma = {self.gamma} must be in (0, 1].")
        if self.exploration.variance < 0:
            raise ConfigError(f"agent.exploration.variance = {self.exploration.variance} must be >= 0 (V^2).")


class ActorNet(nn.Module):
    """pixels (B, 1, H, W) uint8 + vector (B, n) -> action (B, 2) in +-v_max."""

    def __init__(self, vector_dim: int, image_size: int | None, cfg: ActorConfig, v_max: float) -> None:
        super().__init__()
        self.v_max = v_max
        self.cnn = None
        features = 0
        if image_size is not None:
            self.cnn = nn.Sequential(
                nn.Conv2d(1, cfg.conv_channels, cfg.kernel, stride=cfg.stride),
                nn.ReLU(),
                nn.MaxPool2d(cfg.pool),
                nn.Flatten(),
            )
            # channels_last: oneDNN's backward for a 1-channel 8x8 convolution is ~5x faster in it
            self.cnn.to(memory_format=torch.channels_last)
            with torch.no_grad():
                features = self.cnn(torch.zeros(1, 1, image_size, image_size)).shape[-1]
        self.mlp = MLP(
            in_features=features + vector_dim, out_features=2, num_cells=list(cfg.hidden), activation_class=nn.ReLU
        )

    def forward(self, *inputs: torch.Tensor) -> torch.Tensor:
        if self.cnn is not None:
            pixels, vector = inputs
            batch = pixels.shape[:-3]
            img = (pixels.reshape(-1, *pixels.shape[-3:]).float() / 255.0).contiguous(memory_format=torch.channels_last)
            feats = self.cnn(img).reshape(*batch, -1)
            x = torch.cat([feats, vector], -1)
        else:
            (x,) = inputs
        return self.v_max * torch.tanh(self.mlp(x))


class CriticNet(nn.Module):
    def __init__(self, in_dim: int, cfg: CriticConfig) -> None:
        super().__init__()
        self.mlp = MLP(in_features=in_dim + 2, out_features=1, num_cells=list(cfg.hidden), activation_class=nn.ReLU)

    def forward(self, state: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.mlp(torch.cat([state, action], -1))


@dataclass
class PolicySpec:
    """Everything needed to rebuild the actor without Hydra (saved in policy checkpoints)."""

    vector_dim: int
    image_size: int | None
    v_max: float
    obs_mode: str
    actor: ActorConfig

    def to_dict(self) -> dict:
        return {
            "vector_dim": self.vector_dim,
            "image_size": self.image_size,
            "v_max": self.v_max,
            "obs_mode": self.obs_mode,
            "actor": dict(vars(self.actor)),
        }

    @classmethod
    def from_dict(cls, d: dict) -> PolicySpec:
        return cls(d["vector_dim"], d["image_size"], d["v_max"], d["obs_mode"], ActorConfig(**d["actor"]))


def actor_in_keys(spec: PolicySpec) -> list[str]:
    return ["pixels", "observation"] if spec.image_size is not None else ["observation"]


def make_actor(spec: PolicySpec) -> TensorDictModule:
    net = ActorNet(spec.vector_dim, spec.image_size, spec.actor, spec.v_max)
    return TensorDictModule(net, in_keys=actor_in_keys(spec), out_keys=["action"])


def policy_spec_for(env, cfg: AgentConfig) -> PolicySpec:
    core = env.core if hasattr(env, "core") else env.base_env.core
    image = core.obs_cfg.size if core.renderer is not None else None
    return PolicySpec(core.vector_dim, image, float(core.sim.p.V_max.min()), core.obs_cfg.mode, cfg.actor)


@dataclass
class DDPGAgent:
    actor: TensorDictModule
    critic: ValueOperator
    exploration_policy: TensorDictSequential
    ou: OrnsteinUhlenbeckProcessModule
    loss: DDPGLoss
    target_updater: SoftUpdate
    optim_actor: torch.optim.Optimizer
    optim_critic: torch.optim.Optimizer
    spec: PolicySpec


def make_ddpg_agent(env, cfg: AgentConfig) -> DDPGAgent:
    """Actor, critic, OU exploration, DDPGLoss with a TD(0) estimator at gamma, SoftUpdate, Adam."""
    spec = policy_spec_for(env, cfg)
    actor = make_actor(spec)
    critic_key = cfg.critic.input
    critic_dim = env.observation_spec[critic_key].shape[-1]
    critic = ValueOperator(CriticNet(critic_dim, cfg.critic), in_keys=[critic_key, "action"])
    # initialise lazy shapes with a fake batch
    td = env.fake_tensordict()
    actor(td)
    critic(td)
    ex = cfg.exploration
    ou = OrnsteinUhlenbeckProcessModule(
        spec=env.action_spec.clone(),
        sigma=float(ex.variance) ** 0.5,
        theta=ex.theta,
        dt=ex.dt,
        eps_init=ex.eps_init,
        eps_end=ex.eps_end,
        annealing_num_steps=max(1, ex.annealing_frames),
        safe=True,  # keep noisy actions inside +-V_max
    )
    exploration_policy = TensorDictSequential(actor, ou)
    loss = DDPGLoss(actor, critic, loss_function=cfg.loss_function, delay_actor=True, delay_value=True)
    loss.make_value_estimator(ValueEstimators.TD0, gamma=cfg.gamma)
    updater = SoftUpdate(loss, tau=cfg.tau)
    optim_actor = torch.optim.Adam(
        loss.actor_network_params.values(True, True), lr=cfg.lr_actor, weight_decay=cfg.weight_decay
    )
    optim_critic = torch.optim.Adam(
        loss.value_network_params.values(True, True), lr=cfg.lr_critic, weight_decay=cfg.weight_decay
    )
    return DDPGAgent(actor, critic, exploration_policy, ou, loss, updater, optim_actor, optim_critic, spec)
