# The baseline with full-amplitude strokes: faster swimming for path following, looser heading.
amplitude: 25.0
kp: 8.0
kd: 40.0
period_steps: 4
