# hydra/launcher=slurm: Hydra's submitit SLURM launcher with the run's own resources, from its
# config (a preset sets them as it sets everything else; --cfg hydra prints them resolved):
#   fishrl-train -m experiment=hold seed=0,1,2 hydra/launcher=slurm hydra.launcher.partition=<it>
#   fishrl-train -m experiment=hold seed=0,1 hydra/launcher=slurm cluster.time_limit_min=30
defaults:
  - submitit_slurm

cpus_per_task: ${torch_threads}          # the threads the run asks torch for
mem_gb: ${cluster.mem_gb}
timeout_min: ${cluster.time_limit_min}
array_parallelism: ${cluster.array_parallelism}
signal_delay_s: 120                      # SLURM's signal this long before --time: the run checkpoints
max_num_timeout: 3                       # a job past its --time is submitted again, and resumes
