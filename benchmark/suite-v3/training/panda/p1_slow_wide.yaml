name: train_panda_slow_wide
description: Training only (never scored). The Panda on a slow, wide reference (omega 0.3 rad/s, other amplitudes and offsets than the scored scenario's), the fault on joint 2 at other onsets.
robot: panda
study:
  seed: 421
  duration: 10.0
  set:
    trajectory.omega: 0.3
    trajectory.amplitude: [0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3]
    trajectory.offset: [-0.3, -1.0, -0.1, -2.4, -0.2, 1.3, 0.5]
    initial_positions: [0.0, -0.7, 0.2, -2.1, 0.1, 1.6, 0.8]
  random:
    fault.onset: {uniform: [1.0, 8.0]}
    fault.bias.amplitude: {uniform: [5.0, 20.0]}
    initial_error: {normal: [0.0, 0.001]}
