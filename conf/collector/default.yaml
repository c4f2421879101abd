frames_per_batch: 64     # env frames per iteration (a multiple of env.num_envs)
total_frames: 100000
init_random_frames: 1000 # random actions (and no updates) before this
total_episodes: null     # also stop after this many episodes (paper_yaw: 5000)
