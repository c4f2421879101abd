# Replay buffer on disk (LazyMemmapStorage): the paper's 1,000,000 pixel transitions need ~33 GB.
size: 1000000
storage: memmap
scratch_dir: null        # default: <run_dir>/buffer
checkpoint: true         # (memmap storage is already on disk)
