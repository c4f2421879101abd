# Eq 22 with Q read in the order the text implies (SPEC "Reward", second reading): "the yaw angle
# and total velocity are weighted more than the rest" and y* = (omega*, v*, alpha*), so 2000 goes to
# v_total and 0.01 to alpha. Our Q is always over [theta, omega, alpha, v_total]:
#   fishrl-train experiment=fast_yaw reward=paper_text
eta: 1.212e-7
Q: [2.0, 0.05, 0.01, 2000.0]  # theta, omega, alpha, v_total
R: [0.001, 0.0, 0.001, 0.0]   # V1, V2, V3, V4
effort_on: voltages
