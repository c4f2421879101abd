"""Agents from TorchRL's losses (the paper's DDPG; TD3 and SAC beside it), their networks, and
checkpoints. `make_agent` picks the algorithm named by `agent.algorithm`."""

from fishrl.agents.base import Agent
from fishrl.agents.checkpoint import CheckpointError, load_policy, save_policy
from fishrl.agents.ddpg import make_ddpg_agent
from fishrl.agents.sac import make_sac_agent
from fishrl.agents.td3 import make_td3_agent
from fishrl.config import AgentConfig

BUILDERS = {"ddpg": make_ddpg_agent, "td3": make_td3_agent, "sac": make_sac_agent}


def make_agent(env, cfg: AgentConfig, device: str = "cpu") -> Agent:
    """The agent `cfg.algorithm` names, its networks shaped by `env`'s specs, on `device`."""
    return BUILDERS[cfg.algorithm](env, cfg, device)


__all__ = ["Agent", "AgentConfig", "CheckpointError", "load_policy", "make_agent", "make_ddpg_agent", "save_policy"]
