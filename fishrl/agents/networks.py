"""The networks every agent shares (SPEC "Learning"): the paper's actor and the critic.

Actor: CNN on `pixels` (kernel 8x8, stride 2, ReLU, max pooling, flatten) concatenated with the
`observation` vector, then an MLP 300 x 400, tanh scaled to +-V_max (for `obs=state` the CNN is
dropped and the MLP reads the vector). With `head="tanh_normal"` (SAC) the MLP gives the loc and
scale of a TanhNormal instead, and the module's own output is that distribution's deterministic
action, v_max * tanh(loc): what evaluation and checkpoints use. Critic: MLP 300 x 400 on (critic
input, action); by default the critic input is the env's privileged `state` (the vector plus psi1,
psi1_dot, psi2, psi2_dot), not the image: the critic only exists during training, the joint angles
and rates are exactly what the image encodes (Eqs 19-21), and skipping a second CNN halves the
cost of each update.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torch.nn import functional as F
from torchrl.modules import MLP, NormalParamExtractor

from fishrl.config import OBS_KEYS, ActorConfig, CriticConfig, ObsConfig, cnn_cells, image_channels, obs_of

HEADS = ("deterministic", "tanh_normal")


@torch.library.custom_op("fishrl::max_pool", mutates_args=())
def _max_pool(x: torch.Tensor, k: int) -> tuple[torch.Tensor, torch.Tensor]:
    """ATen's `max_pool2d_with_indices` (window = stride = k), opaque to inductor.

    Inside the compiled update inductor would lower max-pool and its backward into its own
    kernels, scalar for 8 channels_last channels: 4.4 and 5.0 ms of a paper_yaw update where
    ATen's kernels take 1.1 and 0.7 (docs/performance.md, "The loop profiled"). As a custom op
    the graph calls ATen's; the values and gradients are `nn.MaxPool2d(k)`'s.
    """
    return F.max_pool2d_with_indices(x, [k, k])


@_max_pool.register_fake
def _(x: torch.Tensor, k: int) -> tuple[torch.Tensor, torch.Tensor]:
    return F.max_pool2d_with_indices(x, [k, k])  # on fake tensors: the shapes and strides ATen gives


@torch.library.custom_op("fishrl::max_pool_backward", mutates_args=())
def _max_pool_backward(grad: torch.Tensor, x: torch.Tensor, indices: torch.Tensor, k: int) -> torch.Tensor:
    """ATen's max-pool backward: each window's gradient to the input its index names."""
    return torch.ops.aten.max_pool2d_with_indices_backward(grad, x, [k, k], [k, k], [0, 0], [1, 1], False, indices)


@_max_pool_backward.register_fake
def _(grad: torch.Tensor, x: torch.Tensor, indices: torch.Tensor, k: int) -> torch.Tensor:
    return torch.empty_like(x)


def _setup_context(ctx, inputs, output) -> None:
    x, k = inputs
    ctx.save_for_backward(x, output[1])
    ctx.mark_non_differentiable(output[1])
    ctx.k = k


def _backward(ctx, grad: torch.Tensor, _: torch.Tensor) -> tuple[torch.Tensor, None]:
    x, indices = ctx.saved_tensors
    return _max_pool_backward(grad.contiguous(memory_format=torch.channels_last), x, indices, ctx.k), None


_max_pool.register_autograd(_backward, setup_context=_setup_context)


def max_pool(x: torch.Tensor, k: int) -> torch.Tensor:
    """`nn.MaxPool2d(k)(x)`, values and gradients alike, through ATen's kernels (`_max_pool`)."""
    return _max_pool(x, k)[0]


class ActorNet(nn.Module):
    """pixels (B, C, H, W) uint8 + vector (B, n) -> action (B, 2) in +-v_max (C = 1, or 2 for obs=camera).

    The CNN is conv -> ReLU -> max-pool(k) -> flatten, computed as conv -> max-pool -> ReLU
    (the same values and gradients: ReLU is monotone and zero-gradient where the window's max is
    <= 0) on the image cropped to the rows and columns the pooling reads (max-pool drops a
    remainder: 128 -> 61 conv outputs -> 60 pooled, so 126 input pixels).
    """

    def __init__(
        self,
        vector_dim: int,
        image_size: int | None,
        cfg: ActorConfig,
        v_max: float,
        head: str = "deterministic",
        channels: int = 1,
    ) -> None:
        super().__init__()
        if head not in HEADS:
            raise ValueError(f"actor head {head!r} is unknown; choose one of {HEADS}")
        self.v_max, self.head = v_max, head
        self.cnn = None
        features = 0
        if image_size is not None:
            self.cnn = nn.Sequential(
                nn.Conv2d(channels, cfg.conv_channels, cfg.kernel, stride=cfg.stride),
                nn.ReLU(),
                nn.MaxPool2d(cfg.pool),
                nn.Flatten(),
            )
            # channels_last: oneDNN's backward for a 1-channel 8x8 convolution is ~5x faster in it
            self.cnn.to(memory_format=torch.channels_last)  # type: ignore[call-overload]  # Module.to takes it
            self.pool = cfg.pool
            pooled = cnn_cells(image_size, cfg)
            self.crop = (pooled * cfg.pool - 1) * cfg.stride + cfg.kernel
            features = cfg.conv_channels * pooled * pooled
        self.feature_dim = features
        out = 2 if head == "deterministic" else 4  # (loc, scale) per action for tanh_normal
        self.mlp = MLP(
            in_features=features + vector_dim, out_features=out, num_cells=list(cfg.hidden), activation_class=nn.ReLU
        )
        self.extract = NormalParamExtractor()  # scale = softplus biased to 1 at 0 (TorchRL's default)

    def features(self, pixels: torch.Tensor) -> torch.Tensor:
        """uint8 images (N, C, H, W) -> CNN features (N, F), what `self.cnn` computes."""
        assert self.cnn is not None, "an obs=state actor has no CNN"
        conv = self.cnn[0]
        img = pixels[..., : self.crop, : self.crop].float() / 255.0
        y = conv(img.contiguous(memory_format=torch.channels_last))
        return torch.relu(max_pool(y, self.pool)).flatten(1)

    def trunk(self, *inputs: torch.Tensor) -> torch.Tensor:
        """(pixels, vector) or (vector,) -> the MLP's raw output."""
        if self.cnn is not None:
            pixels, vector = inputs
            batch = pixels.shape[:-3]
            feats = self.features(pixels.reshape(-1, *pixels.shape[-3:])).reshape(*batch, -1)
            x = torch.cat([feats, vector], -1)
        else:
            (x,) = inputs
        return self.mlp(x)

    def act_and_features(self, pixels: torch.Tensor, vector: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(pixels (N, C, H, W), vector (N, n)) -> (the deterministic action, the CNN features): one
        pass for a loss that also reads the features (distillation's auxiliary head)."""
        feats = self.features(pixels)
        return self._squash(self.mlp(torch.cat([feats, vector], -1))), feats

    def distribution_params(self, *inputs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """loc and scale of the TanhNormal (head tanh_normal): what SAC's ProbabilisticActor reads."""
        return self.extract(self.trunk(*inputs))

    def forward(self, *inputs: torch.Tensor) -> torch.Tensor:
        """The deterministic action in +-v_max (for tanh_normal: the TanhNormal's deterministic
        sample, v_max * tanh(loc))."""
        return self._squash(self.trunk(*inputs))

    def _squash(self, out: torch.Tensor) -> torch.Tensor:
        if self.head == "tanh_normal":
            out = out[..., :2]  # NormalParamExtractor's loc half
        return self.v_max * torch.tanh(out)


class DistributionParams(nn.Module):
    """An `ActorNet`'s (loc, scale), as a module for TorchRL's ProbabilisticActor (same parameters)."""

    def __init__(self, net: ActorNet) -> None:
        super().__init__()
        self.net = net

    def forward(self, *inputs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return self.net.distribution_params(*inputs)


class CriticNet(nn.Module):
    def __init__(self, in_dim: int, cfg: CriticConfig) -> None:
        super().__init__()
        self.mlp = MLP(in_features=in_dim + 2, out_features=1, num_cells=list(cfg.hidden), activation_class=nn.ReLU)

    def forward(self, state: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.mlp(torch.cat([state, action], -1))


HEADS = ("deterministic", "tanh_normal")
MAX_VECTOR_DIM = 4096  # the actor's vector holds 7 to 15 numbers
MAX_IMAGE_SIZE = 4096


def _count(value, most: int) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= most


@dataclass
class PolicySpec:
    """Everything needed to rebuild the actor without Hydra (saved in policy checkpoints)."""

    vector_dim: int
    image_size: int | None
    v_max: float
    obs_mode: str
    actor: ActorConfig
    head: str = "deterministic"
    """'deterministic' (DDPG, TD3) or 'tanh_normal' (SAC): the actor's output layer."""
    render: dict | None = None
    """The images' `rho`, `filler` and outline `shape` (and obs=camera's `camera`), so evaluation
    draws the images training saw; None for obs=state."""
    speed_command: dict | None = None
    """{"hold": v*, "go": v*} (cm/s) of a policy trained on commanded speeds (`task.speed_command`):
    the yaw suites ask it for `hold`, the path suites for `go`; None: every suite's own v*."""

    def __post_init__(self) -> None:
        """A crafted checkpoint's spec is refused before anything is built from it (ValueError,
        which `load_policy` names as the file's): stride=0 divided by zero, vector_dim=2e8 asked
        for 25.6 GB."""
        if not _count(self.vector_dim, MAX_VECTOR_DIM):
            raise ValueError(f"spec.vector_dim = {self.vector_dim!r} must be an integer in [1, {MAX_VECTOR_DIM}]")
        if self.image_size is not None and not _count(self.image_size, MAX_IMAGE_SIZE):
            raise ValueError(
                f"spec.image_size = {self.image_size!r} must be null or an integer in [1, {MAX_IMAGE_SIZE}]"
            )
        if isinstance(self.v_max, bool) or not isinstance(self.v_max, (int, float)) or not 0 < self.v_max < 1e6:
            raise ValueError(f"spec.v_max = {self.v_max!r} must be a number of volts > 0")
        if self.head not in HEADS or self.obs_mode not in OBS_KEYS:
            raise ValueError(
                f"spec.head = {self.head!r} (one of {HEADS}), spec.obs_mode = {self.obs_mode!r} ({OBS_KEYS})"
            )
        if self.image_size is not None:
            cnn_cells(self.image_size, self.actor)

    @property
    def image_channels(self) -> int:
        """The images' channels of the obs it was trained on (`image_channels`)."""
        return image_channels(obs_of(self.obs_mode)["mode"])

    def to_dict(self) -> dict:
        return {
            "vector_dim": self.vector_dim,
            "image_size": self.image_size,
            "v_max": self.v_max,
            "obs_mode": self.obs_mode,
            "actor": dict(vars(self.actor)),
            "head": self.head,
            "render": self.render,
            "speed_command": self.speed_command,
        }

    @classmethod
    def from_dict(cls, d: dict) -> PolicySpec:
        """The spec `to_dict` wrote; every key is required (a KeyError names the missing one)."""
        return cls(
            vector_dim=d["vector_dim"],
            image_size=d["image_size"],
            v_max=d["v_max"],
            obs_mode=d["obs_mode"],
            actor=ActorConfig(**d["actor"]),
            head=d["head"],
            render=d["render"],
            speed_command=d["speed_command"],
        )


def actor_in_keys(spec: PolicySpec) -> list[str]:
    return ["pixels", "observation"] if spec.image_size is not None else ["observation"]


def make_actor(spec: PolicySpec) -> TensorDictModule:
    """The deterministic policy: inputs -> `action` (evaluation, validation, checkpoints)."""
    net = ActorNet(spec.vector_dim, spec.image_size, spec.actor, spec.v_max, spec.head, spec.image_channels)
    return TensorDictModule(net, in_keys=actor_in_keys(spec), out_keys=["action"])


def policy_spec_for(env, cfg: ActorConfig, head: str = "deterministic") -> PolicySpec:
    """The actor's shape from the env's specs: the vector, the image (when there is one), the bounds."""
    obs = env.observation_spec
    image = obs["pixels"].shape[-1] if "pixels" in obs.keys() else None
    v_max = float(env.action_spec.space.high.min())
    core = fish_core(env)
    key = core.obs_cfg.key if core is not None else ("pixels" if image else "state")
    render = render_settings(core.obs_cfg) if core is not None and image else None
    command = speed_command_of(getattr(core.task, "cfg", None)) if core is not None else None
    return PolicySpec(obs["observation"].shape[-1], image, v_max, key, cfg, head, render, command)


def speed_command_of(task_cfg) -> dict | None:
    """A task config's commanded speeds as a checkpoint records them, or None (one v* for all)."""
    command = getattr(task_cfg, "speed_command", None)
    if command is None or not command.enabled:
        return None
    return {"hold": float(command.hold), "go": float(command.go)}


def fish_core(env):
    """The `FishCore` behind a FishEnv, bare or transformed; None for any other env."""
    return getattr(getattr(env, "base_env", env), "core", None)


def render_settings(obs: ObsConfig) -> dict:
    """What a pixel policy's checkpoint records of how its images were drawn (besides their size);
    an obs=camera policy's also how its camera frame was."""
    drawn = {"rho": obs.rho, "filler": obs.filler, "shape": asdict(obs.shape)}
    if obs.mode == "camera":
        drawn["camera"] = asdict(obs.camera)
    return drawn
