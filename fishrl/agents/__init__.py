"""Agents: the paper's DDPG from TorchRL parts, and checkpoints."""

from fishrl.agents.checkpoint import CheckpointError, load_policy, save_policy
from fishrl.agents.ddpg import AgentConfig, make_ddpg_agent

__all__ = ["AgentConfig", "CheckpointError", "load_policy", "make_ddpg_agent", "save_policy"]
