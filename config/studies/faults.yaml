# The Monte Carlo of faults of docs/studies.md: every law meets the same 200 random faults
# (common random numbers), 10 s each, the fault acting from 2-8 s.
# Recreated from docs/studies.md's description on 2026-12-16: the file of that page was never
# committed (the .gitignore line `studies/` also matched config/studies/), so the draws here
# follow the page's distributions but are not guaranteed to be the page's draws.
laws: [ftsmc, aftc_stsmc, pftc_stsmc, nn_stsmc]   # the paper's four (all: the baselines too)
runs: 200
seed: 1
duration: 10.0
random:
  fault.joint: {choice: [joint1, joint2, joint3]}
  fault.onset: {uniform: [2.0, 8.0]}
  fault.rho.form: {choice: [sine, constant]}
  fault.rho.offset: {uniform: [0.0, 0.3]}
  fault.rho.amplitude: {uniform: [0.0, 0.5]}
  fault.bias.form: {choice: [sine, constant]}
  fault.bias.offset: {uniform: [-20.0, 20.0]}
  fault.bias.amplitude: {uniform: [0.0, 100.0]}
  uncertainty.scale: {loguniform: [0.5, 2.0]}
  initial_error: {normal: [0.0, 0.005]}
