# A sine sampled at each action step (zero-order hold).
_target_: fishrl.inputs.SineInput
amplitude: 25.0
frequency: 0.5     # Hz
phase: 0.0         # rad
bias: 0.0
channel: u2        # u1 | u2 | both
