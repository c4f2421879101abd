#!/usr/bin/env bash
# Open-loop +-25 V flapping under each reading of the paper and each integrator: how much do the
# SPEC's choices (docs/reproduction.md M8, M11) change the trajectory? One CSV+PNG per job.
fishrl-simulate -m input=square duration=20 sim.angle_of_attack=atan2,atan sim.integrator=rk4,euler fish=paper,twitchy_damped hydra.sweep.dir=multirun/simulate_readings "$@"
