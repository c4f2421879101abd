# Table 1 of Rajendran & Zhang (2022), as printed (SPEC "Units": no conversion anywhere).
# Geometry (cm)
l1: 5.0          # head link
l2: 5.0          # body link
l3: 5.0          # tail link
# Rigid body and hydrodynamics (g-cm-s)
M_f: 10.0        # fish mass (g)
M_x: 0.85        # added mass along x (g)
M_y: 1.25        # added mass along y (g)
J_z: 0.0035      # yaw inertia (g cm^2): tiny, so yaw is twitchy
K_D: 0.5         # drag
K_Da: 0.0007     # drag along angle of attack
K_L: 2.17        # lift
K_j1: 0.004      # thrust of joint j1
K_j2: 0.05       # thrust of joint j2
K_M: 0.00105     # quadratic yaw damping
K_M1: 0.25       # moment arm of j1 thrust (cm)
K_M2: 0.25       # moment arm of j2 thrust (cm)
# SCP muscles
M_m: 0.05        # actuator mass (g)
R_m: 8.0         # resistance (ohm)
C_th: 0.5        # thermal mass (W s/degC)
lam: 0.85        # thermal conductivity (W/degC)
k_m: 1.65        # stiffness
b_m: 1.1         # damping
c_m: 0.03        # thermal constant
T0: 25.0         # ambient (degC)
V_max: 25.0      # input limit (V)
# SPEC reading: regularization of the flap rate at psi = 0
psi_dot_eps: 0.05
