#!/usr/bin/env bash
# The classical baseline on every evaluation suite (no checkpoint needed); figures from the folders.
fishrl-eval -m policy=baseline eval=yaw_grid,yaw_manoeuvre,waypoints,line hydra.sweep.dir=multirun/baseline_suites "$@"
