name: train_panda_fast_joint4
description: Training only. The Panda on a faster reference (omega 0.8 rad/s, small amplitudes) with the fault on joint 4.
robot: panda
study:
  seed: 422
  duration: 10.0
  set:
    trajectory.omega: 0.8
    trajectory.amplitude: [0.15, 0.15, 0.15, 0.15, 0.15, 0.15, 0.15]
    trajectory.offset: [0.1, -0.9, 0.1, -2.3, 0.1, 1.5, 0.7]
    initial_positions: [0.25, -0.75, 0.25, -2.15, 0.25, 1.65, 0.85]
    fault.joint: panda_joint4
  random:
    fault.onset: {uniform: [1.0, 8.0]}
    fault.bias.amplitude: {uniform: [5.0, 20.0]}
    initial_error: {normal: [0.0, 0.001]}
