name: train_fast_joint1
description: Training only. A fast reference (omega 1.2 rad/s, small amplitudes) with the fault on joint 1.
study:
  seed: 402
  duration: 10.0
  set:
    trajectory.omega: 1.2
    trajectory.amplitude: [0.3, 0.25, 0.3]
    trajectory.offset: [0.1, -0.1, 0.2]
    initial_positions: [0.4, 0.15, 0.5]
    fault.joint: joint1
  random:
    fault.onset: {uniform: [1.0, 8.0]}
    fault.bias.amplitude: {uniform: [20.0, 100.0]}
    initial_error: {normal: [0.0, 0.001]}
