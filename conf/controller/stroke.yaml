# The classical baseline (fishrl/controllers/heading.py): a square-wave tail stroke biased by PD on theta_e.
amplitude: 5.0     # V
kp: 8.0            # V per rad of heading error
kd: 40.0           # V per rad/s of yaw rate
period_steps: 4    # action steps per stroke (2 s)
