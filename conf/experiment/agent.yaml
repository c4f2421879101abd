# @package _global_
# The paper's one agent (Figs 7-10 from one policy_best.pt): it turns, holds its heading while it
# swims, and follows waypoints and lines with theta* from the path every action step.
#   fishrl-train experiment=agent               (~15-20 min on a 2-core CPU, obs=state)
#   fishrl-eval -m policy=<run>/checkpoints/policy_best.pt eval=yaw_manoeuvre,yaw_grid,waypoints,line
# The recommended hold preset (hold: the hold reward + abs(theta_e) weight 8) with
# path_follow's two changes (docs/reproduction.md, "One agent"):
#   reward=swim + heading_abs 8   Q_v = 0.5 pays for speed, so the fish swims while it holds
#   task.retarget_prob 0.03       moving targets: turns started while swimming, as on a path
#   validation.suite=agent        the best policy holds the validation grid AND visits the
#                                 validation square AND converges on the validation line
defaults:
  - /experiment/hold
  - override /reward: swim
name: agent
reward:
  heading_abs: 8.0
task:
  retarget_prob: 0.03
validation:
  suite: agent
  interval_frames: 20000   # ~12 s each: the 36-target grid, 600 s of waypoints and 300 s of line
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 120
  mem_gb: 4
