"""Shared test set-up: one torch thread (fast on small CPUs) and the tests folder on sys.path."""

import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).parent))
torch.set_num_threads(1)
