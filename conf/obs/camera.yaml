# Beyond the paper: images only. The body-curvature image and an overhead camera frame (the fish,
# its recent path, the heading to hold; fishrl/render/camera.py) as two channels; the vector is
# only the command (omega*, v*, alpha*): no heading, velocity or yaw-rate sensor.
mode: camera
size: 128
rho: 5.0
filler: numba
camera:
  frame: ego                  # ego (turns with the fish) | world (north up)
  rho: 4.0                    # px/cm of the camera frame: 128 px = 32 cm of tank
  trail_steps: 10             # the recent path: one dot per action step
  ray_cm: 15.0                # the ray along the heading to hold
  lag_steps: 1                # the frame overlaid at level 128: this many action steps before
