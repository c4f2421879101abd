"""Privileged-teacher distillation (DAgger): shipped obs=state policies teach an actor (pixels or state).

Why: DDPG from pixels learns the CNN from a critic's gradient, ~124k updates of ~60 ms (~2 h on
2 cores). A state policy that holds exists, and the image encodes what it reads (the joint angles
and their change, Eqs 19-21), so the paper's CNN actor can learn the teacher's action by
regression on the images of the states the *student* visits (DAgger, Ross et al. 2011), which
needs a few thousand supervised steps. `fishrl-train ... distill.teacher=<policy_best.pt>` runs
this instead of `agent.algorithm`, into the same run folder layout (policy.pt, policy_best.pt,
metrics.csv, learning curve, card).

Each round: run the batched env for `frames_per_iteration` frames, each fish's action the
teacher's with probability beta (x `beta_decay` per round) and the student's otherwise (plus
optional noise); label every visited step with the teacher's noise-free action on the privileged
`state`; aggregate; `updates_per_iteration` Adam steps of the mean squared action error (in units
of V_max) on draws from the aggregate (optionally averaging the weights, `distill.average`);
validate the student (`cfg.validation`) -> policy_best.pt;
checkpoint. With `distill.hold_teacher` (a commanded-speed student, `task.speed_command`), two
teachers label: that one the hold episodes, `teacher` the go episodes (`CommandedTeachers`), so
one actor learns the behaviours that DDPG found only in two policies. A resumed run restores the
student, Adam, the aggregate, the counters and the RNGs exactly, and every round starts its fish
afresh, so a resumed run collects what a straight one does.

The maths only: the run's files, log, validation, kept policies, checkpoints and card are the one
loop's (`fishrl.train`), which steps `DistillLearner` a round at a time. Long because DAgger is one
algorithm whose parts only it uses: its teachers, its aggregate, the round's collection, the fit
and the learner that steps them.
"""

from __future__ import annotations

import copy
import functools
import logging
import math
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import OmegaConf
from torch import nn
from torch.nn import functional as F

from fishrl.agents.checkpoint import CheckpointError, load_policy
from fishrl.agents.networks import make_actor, policy_spec_for, speed_command_of
from fishrl.config import AgentConfig, DistillConfig
from fishrl.config.observation import STATE_EXTRA_FIELDS, VECTOR_FIELDS
from fishrl.learner import LEARNERS, Learner
from fishrl.replay import tensor_bytes
from fishrl.run.card import run_folder_of
from fishrl.run.state import TrainState

log = logging.getLogger(__name__)

THETA_ERROR = VECTOR_FIELDS.index("theta_error")  # in the actor's vector (radians)
SPEED_TARGET = VECTOR_FIELDS.index("speed_target")  # v* (cm/s), the commanded mode with task.speed_command


def load_teacher(
    path: str | Path, state_width: int, speed_command: dict | None = None, key: str = "distill.teacher"
) -> torch.nn.Module:
    """The teacher's network (obs=state: it reads the env's privileged `state`), frozen. It must
    have been trained on this run's commanded speeds (`task.speed_command`), or none as here: v* is
    in what it reads, and a speed it never saw would label every action wrongly."""
    actor, spec, _ = load_policy(path)
    if spec.image_size is not None or spec.vector_dim != state_width:
        raise CheckpointError(
            f"{key} = {path} reads obs={spec.obs_mode} (vector {spec.vector_dim}, image {spec.image_size}); "
            f"a teacher must be an obs=state policy reading the {state_width}-wide state, e.g. "
            "docs/runs/yaw_hold_l1_stronger_seed0/checkpoints/policy_best.pt."
        )
    if spec.speed_command != speed_command:
        raise CheckpointError(
            f"{key} = {path} was trained with the commanded speeds {spec.speed_command}, this run's "
            f"task.speed_command gives {speed_command}; set task.speed_command as the teacher's preset does "
            "(its config.yaml), or pick a teacher trained on this run's."
        )
    net = actor.module.eval()
    for p in net.parameters():
        p.requires_grad_(False)
    return net


def trained_speed(path: str | Path) -> float:
    """The one v* (cm/s) a policy was trained on: `task.targets.speed` in its run's config.yaml,
    beside its checkpoints/ folder (as fishrl-train writes it)."""
    config = run_folder_of(path) / "config.yaml"
    try:
        speed = OmegaConf.load(config).task.targets.speed
        return float(speed)
    except (OSError, ValueError, TypeError, AttributeError) as err:
        raise CheckpointError(
            f"distill.hold_teacher = {path}: its v* is read from {config} (task.targets.speed), which "
            f"could not be read ({err}); give a checkpoint inside its fishrl-train run folder."
        ) from err


class CommandedTeachers(nn.Module):
    """Two teachers of one commanded-speed student (distill.hold_teacher): the rows whose v* is the
    command's `hold` are labelled by `hold`, shown the v* it was trained on instead; the others by
    `go`. Why: in this model one policy trained by DDPG on both modes trades its hold for its swim
    (docs/reproduction.md, "One agent"), while a hold preset and a go policy each do theirs."""

    def __init__(self, hold: nn.Module, hold_speed: float, go: nn.Module, command_hold: float) -> None:
        super().__init__()
        self.hold, self.go = hold, go
        self.hold_speed, self.command_hold = hold_speed, command_hold

    def forward(self, state: torch.Tensor) -> torch.Tensor:
        in_hold = (state[..., SPEED_TARGET] - self.command_hold).abs() < 1e-6
        shown = state.clone()
        shown[..., SPEED_TARGET] = self.hold_speed
        return torch.where(in_hold.unsqueeze(-1), self.hold(shown), self.go(state))


def make_teacher(d, state_width: int, speed_command: dict | None) -> nn.Module:
    """`distill.teacher`, or with `distill.hold_teacher` the pair (`CommandedTeachers`); refused
    before any file is written."""
    teacher = load_teacher(d.teacher, state_width, speed_command)
    if d.hold_teacher is None:
        return teacher
    assert speed_command is not None, "TrainConfig refuses distill.hold_teacher without task.speed_command"
    hold = load_teacher(d.hold_teacher, state_width, None, key="distill.hold_teacher")
    return CommandedTeachers(hold, trained_speed(d.hold_teacher), teacher, speed_command["hold"])


class Aggregate:
    """DAgger's data set: the labelled frames of each round as one chunk (inputs and the teacher's
    action), the oldest rounds dropped beyond `max_frames`. Chunks, not one preallocated block, so
    a checkpoint writes only what is held (torch.save writes a view's whole storage)."""

    def __init__(self, max_frames: int) -> None:
        self.max_frames = max_frames
        self.chunks: list[dict[str, torch.Tensor]] = []

    def __len__(self) -> int:
        return sum(len(c["target"]) for c in self.chunks)

    def add(self, chunk: dict[str, torch.Tensor]) -> None:
        self.chunks.append(chunk)
        while len(self) > self.max_frames:
            self.chunks.pop(0)

    def sample(self, n: int, generator: torch.Generator) -> dict[str, torch.Tensor]:
        """n rows drawn uniformly with replacement, gathered chunk by chunk with `index_select`."""
        sizes = torch.tensor([len(c["target"]) for c in self.chunks])
        starts = torch.cumsum(sizes, 0) - sizes
        rows = torch.randint(int(sizes.sum()), (n,), generator=generator)
        which = torch.searchsorted(starts, rows, right=True) - 1
        parts: dict[str, list[torch.Tensor]] = {k: [] for k in self.chunks[0]}
        for i in which.unique().tolist():
            local = rows[which == i] - starts[i]
            for k, v in self.chunks[i].items():
                parts[k].append(torch.index_select(v, 0, local))
        return {k: torch.cat(v) for k, v in parts.items()}

    def state_dict(self) -> dict:
        return {"chunks": list(self.chunks)}

    def load_state_dict(self, state: dict) -> None:
        self.chunks = list(state["chunks"])


def _inputs(td, keys: list[str]) -> list[torch.Tensor]:
    return [td.get(k) for k in keys]


def collect_round(
    env, student, teacher, keys, frames: int, beta: float, noise: float, v_max: float, g, joints: bool = False
):
    """`frames` env frames under the beta-mixture, from fresh episodes (so a resumed run collects
    what a straight one does: nothing of the env's state outlives a round but its RNG); returns
    the labelled chunk and the round's statistics (finished episodes' rewards, faults). With
    `joints`, the chunk also holds each step's psi1, psi1_dot, psi2, psi2_dot (the auxiliary
    head's targets: the state's fields after the actor's vector)."""
    steps = max(1, frames // env.batch_size[0])
    td = env.reset()
    recorded: dict[str, list[torch.Tensor]] = {k: [] for k in keys}
    recorded["target"] = []
    if joints:
        recorded["joints"] = []
    rewards, faults, episodes = [], 0, 0
    student.eval()
    with torch.no_grad():
        for _ in range(steps):
            label = teacher(td.get("state"))
            own = student(*_inputs(td, keys))
            use_teacher = (torch.rand(len(label), generator=g) < beta).unsqueeze(-1)
            action = torch.where(use_teacher, label, own)
            if noise:
                action = action + noise * torch.randn(action.shape, generator=g)
            for k in keys:
                recorded[k].append(td.get(k).clone())
            recorded["target"].append(label)
            if joints:
                recorded["joints"].append(td.get("state")[:, len(VECTOR_FIELDS) :].clone())
            td.set("action", action.clamp(-v_max, v_max))
            out, td = env.step_and_maybe_reset(td)
            done = out.get(("next", "done")).reshape(-1)
            faults += int(out.get(("next", "info", "physics_fault")).sum())
            if done.any():
                rewards += out.get(("next", "episode_reward")).reshape(-1)[done].tolist()
                episodes += int(done.sum())
    chunk = {k: torch.cat(v) for k, v in recorded.items()}
    stats = {"train/episodes": float(episodes), "train/faults": float(faults)}
    if rewards:
        stats["train/episode_reward"] = float(np.mean(rewards))
    return chunk, stats


class JointsHead(nn.Module):
    """The auxiliary head (distill.aux_weight): CNN features -> psi1, psi1_dot, psi2, psi2_dot,
    each in units of `scale` (its spread in the first round, kept so a resumed run scales alike)."""

    def __init__(self, features: int) -> None:
        super().__init__()
        self.linear = nn.Linear(features, len(STATE_EXTRA_FIELDS))
        self.scale: torch.Tensor
        self.register_buffer("scale", torch.ones(len(STATE_EXTRA_FIELDS)))

    def loss(self, feats: torch.Tensor, joints: torch.Tensor) -> torch.Tensor:
        return F.mse_loss(self.linear(feats), joints / self.scale)


def action_error(pred, target, observation, v_max: float, hold: tuple[float, float] = (1.0, 10.0)):
    """The mean squared action error in units of V_max, each row weighted by `hold = (weight, deg)`:
    `weight` where the row's abs(theta_e) <= deg, 1 elsewhere (normalised by the weights' sum)."""
    err = ((pred - target) / v_max).pow(2).mean(-1)
    weight, deg = hold
    if weight == 1.0:
        return err.mean()
    near = observation[..., THETA_ERROR].abs() <= math.radians(deg)
    w = torch.where(near, weight, 1.0)
    return (w * err).sum() / w.sum()


def fit(
    student,
    optimizer,
    data: Aggregate,
    keys,
    updates: int,
    batch: int,
    v_max: float,
    g,
    stop,
    lr=None,
    aux: tuple[JointsHead, float] | None = None,
    hold: tuple[float, float] = (1.0, 10.0),
    average: tuple[nn.Module, float] | None = None,
) -> tuple[list[float], list[float]]:
    """Up to `updates` Adam steps of the action error (`action_error`, weighted by `hold`), plus
    `weight` x the head's error with `aux = (head, weight)`; stops early on a signal (the caller
    records how many ran). `lr(i)`: the learning rate of the i-th of these steps (None: the
    optimizer's own). With `average = (averaged, decay)`, each step moves `averaged`'s weights
    towards `student`'s by 1 - decay (a Tensor.lerp_ a parameter: torch's AveragedModel would wrap
    the saved actor in another module). Returns each step's action loss and auxiliary loss (empty
    without `aux`)."""
    student.train()
    losses, aux_losses = [], []
    for i in range(updates):
        if stop.requested:
            break
        if lr is not None:
            for group in optimizer.param_groups:
                group["lr"] = lr(i)
        rows = data.sample(batch, g)
        if aux is None:
            pred = student(*_inputs(rows, keys))
            loss = action_error(pred, rows["target"], rows["observation"], v_max, hold)
            total = loss
        else:
            head, weight = aux
            pred, feats = student.act_and_features(*_inputs(rows, keys))
            loss = action_error(pred, rows["target"], rows["observation"], v_max, hold)
            extra = head.loss(feats, rows["joints"])
            total = loss + weight * extra
            aux_losses.append(extra.detach().item())
        optimizer.zero_grad(set_to_none=True)
        total.backward()
        optimizer.step()
        if average is not None:
            averaged, decay = average
            with torch.no_grad():
                for a, p in zip(averaged.parameters(), student.parameters(), strict=True):
                    a.lerp_(p, 1.0 - decay)
        losses.append(loss.detach().item())
    student.eval()
    return losses, aux_losses


def learning_rate(d, done: int, i: int) -> float:
    """The rate of the `i`-th step after `done` steps: linear from `d.lr` to `d.lr * d.lr_end` over
    the run's iterations x updates_per_iteration steps (a function of the step, so a resumed run
    steps as a straight one)."""
    return d.lr * (1.0 - (1.0 - d.lr_end) * (done + i) / (d.iterations * d.updates_per_iteration))


@LEARNERS.add("distill")
class DistillLearner(Learner):
    """DAgger per `cfg.distill`: a step is a round (collect under the beta-mixture, aggregate, fit);
    every whole round is validated, logged and checkpointed. What the checkpoint holds of it: the
    student, Adam, the aggregate, the auxiliary head and the sampling generator (and with
    `distill.average`, the weights Adam steps, `online`, beside their average, the student)."""

    unit = "round"

    reads = ("seed", "distill", "agent", "task")

    def __init__(self, env, run_dir: Path, *, seed: int, distill: DistillConfig, agent: AgentConfig, task) -> None:
        d = self.d = distill
        assert d.teacher is not None, "make_learner picks this learner only with distill.teacher set"
        self.env = env
        width = env.observation_spec["state"].shape[-1]
        self.teacher = make_teacher(d, width, speed_command_of(task))
        self.spec = policy_spec_for(env, agent.actor)
        self.actor = make_actor(self.spec)
        self.student = self.actor.module  # what acts, is validated and is saved
        self.online = copy.deepcopy(self.student) if d.average > 0 else self.student  # what Adam steps
        self.keys = list(self.actor.in_keys)
        self.head = JointsHead(self.student.feature_dim) if d.aux_weight > 0 else None
        params = list(self.online.parameters()) + (list(self.head.parameters()) if self.head is not None else [])
        self.optimizer = torch.optim.Adam(params, lr=d.lr)
        self.data = Aggregate(d.dataset_size)
        self.g = torch.Generator().manual_seed(seed)
        self.total = d.iterations

    def rows(self) -> int:
        return len(self.data)

    def progress(self, counters: dict) -> int:
        return counters["iteration"]

    def done(self, counters: dict) -> bool:
        return counters["iteration"] >= self.d.iterations

    def summary(self, counters: dict) -> dict[str, Any]:
        return {**super().summary(counters), "iterations": counters["iteration"]}

    def steps(self, state: TrainState, stop) -> Iterator[bool]:
        d, counters, head = self.d, state.counters, self.head  # state.pending: a new dict after each log row
        counters.setdefault("collected", 0)  # rounds whose data is in the aggregate
        v_max = self.spec.v_max
        while not self.done(counters):
            i = counters["iteration"]
            beta = d.beta_start * d.beta_decay**i
            t0 = time.perf_counter()
            if counters["collected"] == i:  # this round's data is not in the aggregate yet (a resumed round's is)
                chunk, stats = collect_round(
                    self.env, self.student, self.teacher, self.keys, d.frames_per_iteration, beta,
                    d.action_noise, v_max, self.g, head is not None,
                )  # fmt: skip
                if head is not None and counters["collected"] == 0:
                    head.scale.copy_(chunk["joints"].std(0).clamp_min(1e-6))
                self.data.add(chunk)
                counters["frames"] += len(chunk["target"])
                counters["episodes"] += int(stats.pop("train/episodes"))
                counters["collected"] += 1
                for k, v in stats.items():
                    state.pending.setdefault(k, []).append(v)
            t1 = time.perf_counter()
            state.timers["collect"] += t1 - t0
            todo = (i + 1) * d.updates_per_iteration - counters["updates"]
            lr = functools.partial(learning_rate, d, counters["updates"])
            aux = (head, d.aux_weight) if head is not None else None
            hold = (d.hold_weight, d.hold_deg)
            average = (self.student, d.average) if self.online is not self.student else None
            losses, aux_losses = fit(
                self.online, self.optimizer, self.data, self.keys, todo, d.batch_size, v_max, self.g, stop,
                lr, aux, hold, average,
            )  # fmt: skip
            counters["updates"] += len(losses)
            state.pending.setdefault("distill/loss", []).extend(losses)  # a resumed round logs all its steps
            if aux_losses:
                state.pending.setdefault("distill/aux_loss", []).extend(aux_losses)
            state.timers["update"] += time.perf_counter() - t1
            if counters["updates"] < (i + 1) * d.updates_per_iteration:  # a signal mid-round
                yield False
                return
            counters["iteration"] += 1
            state.pending["distill/beta"] = [beta]
            state.pending["distill/lr"] = [self.optimizer.param_groups[0]["lr"]]  # the round's last step's
            state.pending["distill/dataset_frames"] = [float(len(self.data))]
            yield True

    def validation_due(self, state: TrainState, done: bool, interval: int) -> bool:
        return True  # every round: its student is what the round bought

    def log_due(self, state: TrainState, finished: bool, interval: int) -> bool:
        return True  # a row a round

    def checkpoint_due(self, state: TrainState, interval: int) -> bool:
        return True  # a round is minutes of work: none is lost

    def state_dict(self) -> dict[str, Any]:
        return {
            "student": self.student.state_dict(),
            "online": self.online.state_dict() if self.online is not self.student else None,
            "optimizer": self.optimizer.state_dict(),
            "data": self.data.state_dict(),
            "aux_head": self.head.state_dict() if self.head is not None else None,
            "generator": self.g.get_state(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.student.load_state_dict(state["student"])
        if self.online is not self.student:  # a run saved without averaging starts its copy from the student
            self.online.load_state_dict(state.get("online") or state["student"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.data.load_state_dict(state["data"])
        if self.head is not None:
            self.head.load_state_dict(state["aux_head"])
        self.g.set_state(state["generator"])

    def state_bytes(self) -> int:
        return tensor_bytes(t for c in self.data.chunks for t in c.values()) + (64 << 20)
