name: fault_elsewhere
description: An Eq. 55-shaped fault on a drawn joint, with drawn onset, loss of effectiveness and bias (the Monte Carlo of docs/studies.md).
study:
  seed: 306
  duration: 10.0
  random:
    fault.joint: {choice: [joint1, joint2, joint3]}
    fault.onset: {uniform: [2.0, 8.0]}
    fault.rho.amplitude: {uniform: [0.0, 0.6]}
    fault.bias.amplitude: {uniform: [20.0, 100.0]}
    initial_error: {normal: [0.0, 0.001]}
