# hydra/launcher=ray_cluster: the sweep's jobs on a running Ray cluster (`ray start --head` on the
# head node, `ray start --address=<head>:6379` on each worker), joined by address:
#   fishrl-train -m experiment=hold seed=0,1,2 hydra/launcher=ray_cluster   # the cluster on this machine
#   RAY_ADDRESS=<head>:6379 fishrl-train -m ... hydra/launcher=ray_cluster   # or any cluster
# hydra/launcher=ray starts a Ray instance of its own instead.
defaults:
  - ray

ray:
  init:
    address: auto                # RAY_ADDRESS, else the cluster `ray start` last started on this machine
    object_store_memory: null    # the plugin sets 75 MB by default, which ray.init refuses when joining
