# A voltage step from rest (the SPEC's 25 V step response by default).
_target_: fishrl.inputs.StepInput
u1: 0.0
u2: 25.0
t_start: 0.0
