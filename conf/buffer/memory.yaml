# Replay buffer in RAM. Pixel transitions store each 16,384 B uint8 image once (frames_once, the
# FrameOnceBuffer of fishrl/replay.py): ~16.8 KB each, so 500,000 take ~8.4 GB (TorchRL's storage,
# frames_once: false, keeps the image and the next one: ~33 KB each).
size: 1000000
storage: memory
scratch_dir: null
checkpoint: true         # save the buffer with each training checkpoint
frames_once: true        # pixel observations: each image once (memory storage only)
