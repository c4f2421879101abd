# Replay buffer in RAM (LazyTensorStorage). Pixel transitions store obs and next obs as uint8:
# 2 x 16,384 B + vectors ~= 32.9 KB each, so 100,000 of them take ~3.3 GB.
size: 1000000
storage: memory
scratch_dir: null
checkpoint: true         # save the buffer with each training checkpoint
