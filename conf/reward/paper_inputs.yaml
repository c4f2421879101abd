# Ablation: R on the two inputs [u1, u2] instead of the four voltages.
eta: 1.212e-7
Q: [2.0, 0.05, 2000.0, 0.01]
R: [0.001, 0.001]             # u1, u2
effort_on: inputs
