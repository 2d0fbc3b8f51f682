name: train_ur5_slow_wide
description: Training only (never scored). The UR5 on a slow, wide reference (omega 0.3 rad/s, other amplitudes and offsets than the scored scenario's), the fault on the shoulder-lift joint at other onsets.
robot: ur5
study:
  seed: 411
  duration: 10.0
  set:
    trajectory.omega: 0.3
    trajectory.amplitude: [0.4, 0.3, 0.3, 0.3, 0.3, 0.3]
    trajectory.offset: [-0.2, -1.4, 1.2, -1.6, -1.6, 0.1]
    initial_positions: [0.2, -1.1, 1.5, -1.3, -1.3, 0.4]
  random:
    fault.onset: {uniform: [1.0, 8.0]}
    fault.bias.amplitude: {uniform: [15.0, 45.0]}
    initial_error: {normal: [0.0, 0.001]}
