# How the model is integrated (SPEC "Time").
t_s: 0.01          # physics step (s); must divide t_a
t_a: 0.5           # action step (s): input held for t_a / t_s = 50 physics steps
integrator: rk4    # rk4 (default) | euler
precision: float32 # float32 (default) | float64
backend: auto      # auto (numba when it imports) | numba (fused kernel) | eager (torch reference)
num_threads: 1     # kernel threads; 1 is best when another process shares a 2-core machine
