name: train_slow_wide
description: Training only (never scored). A slow, wide reference (omega 0.3 rad/s, other amplitudes and offsets than Eq. 45's), the Eq. 2 fault on joint 2 at other onsets.
study:
  seed: 401
  duration: 10.0
  set:
    trajectory.omega: 0.3
    trajectory.amplitude: [0.8, 0.6, 0.6]
    trajectory.offset: [-0.2, -0.4, 0.3]
    initial_positions: [0.6, 0.2, 0.9]
  random:
    fault.onset: {uniform: [1.0, 8.0]}
    fault.bias.amplitude: {uniform: [20.0, 100.0]}
    initial_error: {normal: [0.0, 0.001]}
