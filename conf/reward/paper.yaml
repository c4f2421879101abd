# Eq 22 with Table 1 / Section 6.1 weights; R on the four muscle voltages (SPEC default).
eta: 1.212e-7
Q: [2.0, 0.05, 2000.0, 0.01]  # theta, omega, alpha, v_total
R: [0.001, 0.0, 0.001, 0.0]   # V1, V2, V3, V4
effort_on: voltages
