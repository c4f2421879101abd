# Batching and episode length.
num_envs: 1                   # fish simulated in one batched env
t_total: 300.0                # episode length (s): 600 action steps
seed: 0
