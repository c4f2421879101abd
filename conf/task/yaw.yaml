# Yaw control (Section 6.1). Training: theta* = 0 from theta(0) ~ U[-180, 180] deg; the episode
# ends when |theta_e| <= 10 deg or v_total >= v* (the paper's terminalCondition).
defaults:
  - /schema/task@_here_: yaw   # fishrl/configs.py
  - _self_
name: yaw
target_deg: 0.0
init_theta_deg: null          # list of start headings (deg) cycled over the batch; null: uniform
init_range_deg: [-180.0, 180.0]
threshold_deg: 10.0
terminate_on_target: true     # false: the reward does the holding (experiment fast_yaw_hold)
terminate_on_speed: true
targets: {omega: 0.0, alpha: 0.0, speed: 2.0}   # y* = (omega*, alpha*, v*) in rad/s, rad, cm/s
