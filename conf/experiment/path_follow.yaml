# @package _global_
# A yaw policy for path following (Fig 10 beyond the paper): the paper's way, theta* from the
# waypoint or line rule fed to a yaw policy, with a policy trained for it.
#   fishrl-train experiment=path_follow        (~15 min on a 2-core CPU, obs=state)
#   fishrl-eval -m policy=<run>/checkpoints/policy_best.pt eval=waypoints,line
# yaw_hold (reach and hold, 500k frames, annealed OU noise) with:
#   task.retarget_prob 0.03   moving targets: a fresh theta* at random steps (every ~17 s), so an
#                             episode holds turns made while swimming, as on a path
#   reward=swim               Q_v = 0.5: pays for speed (the hold reward has Q_v = 0 and its
#                             policies hardly move)
#   validation.suite=paths    the best policy is the one that visits most waypoints of a
#                             validation square and converges on the line from validation starts
#                             (neither is fishrl-eval's test suite)
defaults:
  - /experiment/ablations/yaw_hold
  - override /reward: swim
name: path_follow
task:
  retarget_prob: 0.03
validation:
  suite: paths
  interval_frames: 20000   # ~8 s each: 600 s of waypoints and 300 s of line
cluster:                 # hydra/launcher=slurm: the job's --time and memory
  time_limit_min: 60
  mem_gb: 4
