# A square wave on one channel; one_sided=true gives strokes that turn the fish.
_target_: fishrl.inputs.SquareInput
amplitude: 25.0
period: 2.0
duty: 0.5
bias: 0.0
one_sided: false
channel: u2        # u1 | u2 | both
