"""fishrl.collect: what the replay buffer keeps of a collected batch, n-step returns among it."""

from __future__ import annotations

import pytest
import torch
from conftest import compose_config
from tensordict import TensorDict

from fishrl.agents import make_agent
from fishrl.collect import Collection, make_train_env
from fishrl.config import typed
from fishrl.errors import ConfigError

GAMMA = 0.9


def _agent_and_env(*overrides: str):
    cfg = typed(compose_config("train", "experiment=debug", "obs=state", *overrides), "train")
    env = make_train_env(**cfg.env_groups())
    return cfg, env, make_agent(env, cfg.agent)


def _batch(env, fish: int, steps: int, done_at: int | None = None) -> TensorDict:
    """A `[fish, time]` batch as the collector gives it: observation t is [t, ...], reward t is t + 1,
    and with `done_at` an episode ends at that step (the next row starts another)."""
    obs = torch.arange(steps, dtype=torch.float32).expand(fish, steps)[..., None].expand(fish, steps, 11).clone()
    done = torch.zeros(fish, steps, 1, dtype=torch.bool)
    if done_at is not None:
        done[:, done_at] = True
    nxt = {"observation": obs + 1, "state": obs + 1, "reward": obs[..., :1] + 1, "done": done, "terminated": done}
    now = {"observation": obs, "state": obs, "action": torch.zeros(fish, steps, 2), "done": torch.zeros_like(done)}
    return TensorDict({**now, "next": TensorDict(nxt, batch_size=[fish, steps])}, batch_size=[fish, steps])


def test_n_step_transitions_sum_the_next_rewards_and_look_that_many_steps_on():
    cfg, env, agent = _agent_and_env()
    collection = Collection(cfg.collector, env, agent, n_steps=3, gamma=GAMMA)
    data = _batch(env, fish=2, steps=6)
    before = data.clone()
    out = collection.transitions(data)
    assert "steps_to_next_obs" in out.keys() and set(out.keys(True, True)) == set(collection.keys)
    rewards = [t + 1.0 for t in range(6)]
    for t in range(6):
        k = min(3, 6 - t)  # the batch's last steps have fewer rewards ahead of them
        summed = sum(GAMMA**i * rewards[t + i] for i in range(k))
        assert out["next", "reward"][0, t, 0].item() == pytest.approx(summed)
        assert out["steps_to_next_obs"][0, t].item() == k
        assert out["next", "observation"][1, t, 0].item() == t + k  # the observation k steps on
    assert (data == before).all()  # the batch itself, whose one-step rewards the statistics read


def test_an_n_step_return_stops_at_the_end_of_its_episode():
    cfg, env, agent = _agent_and_env()
    collection = Collection(cfg.collector, env, agent, n_steps=3, gamma=GAMMA)
    out = collection.transitions(_batch(env, fish=1, steps=6, done_at=1))
    assert out["steps_to_next_obs"][0, :2].flatten().tolist() == [2, 1]  # steps 0 and 1 end at the episode's end
    assert out["next", "reward"][0, 0, 0].item() == pytest.approx(1.0 + GAMMA * 2.0)
    assert out["next", "terminated"][0, 0].item()


def test_one_step_transitions_are_the_batch_as_collected():
    cfg, env, agent = _agent_and_env()
    collection = Collection(cfg.collector, env, agent)
    data = _batch(env, fish=2, steps=4)
    out = collection.transitions(data)
    assert "steps_to_next_obs" not in out.keys()
    torch.testing.assert_close(out["next", "reward"], data["next", "reward"])


def test_the_critic_discounts_an_n_step_target_by_gamma_to_the_n():
    """TorchRL's TD0 target, as the agent's loss builds it, reads `steps_to_next_obs`: the same
    transition with a 3-step record bootstraps with gamma^3 instead of gamma."""
    cfg, env, agent = _agent_and_env(f"agent.gamma={GAMMA}")
    batch = Collection(cfg.collector, env, agent, n_steps=3, gamma=GAMMA).transitions(_batch(env, 1, 4))[0]
    estimator = agent.loss.value_estimator
    three = estimator.value_estimate(batch.clone())
    one = estimator.value_estimate(batch.clone().set("steps_to_next_obs", torch.ones_like(batch["steps_to_next_obs"])))
    reward, bootstrap = batch["next", "reward"], (one - batch["next", "reward"]) / GAMMA
    torch.testing.assert_close(three[:1], (reward + GAMMA**3 * bootstrap)[:1])


def test_n_steps_beyond_a_batchs_steps_per_fish_are_refused():
    typed(compose_config("train", "experiment=debug", "agent.n_steps=4"), "train")  # 8 frames over 2 fish
    with pytest.raises(ConfigError, match=r"agent.n_steps = 5 .* holds 4 steps of each fish"):
        typed(compose_config("train", "experiment=debug", "agent.n_steps=5"), "train")


@pytest.mark.slow
def test_a_run_with_n_step_returns_trains_and_resumes(tmp_path):
    """agent.n_steps reaches the buffer (its rows record how many rewards they sum) and a resume
    restores that buffer."""
    from fishrl.train import train

    over = ("experiment=debug", "obs=state", "agent.n_steps=4")
    first = train(typed(compose_config("train", *over, "collector.total_frames=48"), "train"), tmp_path)
    saved = torch.load(tmp_path / "checkpoints" / "buffer-000000000048.pt", weights_only=False)
    steps = saved["data"]["steps_to_next_obs"]
    assert first["updates"] > 0 and set(steps.unique().tolist()) == {1, 2, 3, 4}
    final = train(typed(compose_config("train", *over, f"resume={tmp_path}"), "train"), tmp_path)
    assert final["frames"] == 96 and final["updates"] > first["updates"]


def test_train_success_does_not_count_episodes_a_fault_ended():
    from fishrl.collect import batch_stats
    from fishrl.reward import TERMS

    n = 4
    fault = torch.tensor([True, True, False, False])
    info = {f"reward_{t}": torch.zeros(n) for t in TERMS} | {"physics_fault": fault}
    nxt = {
        "done": torch.ones(n, 1, dtype=torch.bool),
        "terminated": torch.tensor([[True], [True], [True], [False]]),
        "reward": torch.zeros(n, 1),
        "episode_reward": torch.zeros(n, 1),
        "step_count": torch.ones(n, 1),
        "info": info,
    }
    stats = batch_stats(TensorDict({"next": nxt}, batch_size=[n]))
    assert stats["train/success"] == 0.25  # the one episode that ended on its target, not the two faults
    assert stats["train/physics_faults"] == 2
