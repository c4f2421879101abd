# Ablation / fast training: the image replaced by psi1, psi1_dot, psi2, psi2_dot.
mode: state
