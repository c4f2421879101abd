# How the model is integrated (SPEC "Time").
t_s: 0.01          # physics step (s); must divide t_a
t_a: 0.5           # action step (s): input held for t_a / t_s = 50 physics steps
integrator: rk4    # rk4 (default) | euler
precision: float32 # float32 (default) | float64
backend: auto      # auto (numba when it imports) | numba (fused kernel) | eager (torch reference)
num_threads: 1     # kernel threads; 1 is best when another process shares a 2-core machine
# Readings of the paper (docs/reproduction.md); the defaults are the SPEC's.
angle_of_attack: atan2  # atan2 (SPEC) | atan (literal tan^-1(v_y/v_x))
heating: per_muscle     # per_muscle (SPEC: V_i^2) | pair_input (literal u_pair^2 for both muscles)
