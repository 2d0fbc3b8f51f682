name: train_loe_joint3
description: Training only. A constant loss of effectiveness on joint 3 at another pose (omega 0.7 rad/s).
study:
  seed: 403
  duration: 10.0
  set:
    trajectory.omega: 0.7
    trajectory.amplitude: [0.5, 0.4, 0.4]
    trajectory.offset: [0.0, -0.6, 0.6]
    initial_positions: [0.5, -0.2, 1.0]
    fault.joint: joint3
    fault.rho.form: constant
    fault.bias.form: constant
    fault.bias.offset: 0.0
  random:
    fault.rho.offset: {uniform: [0.3, 0.9]}
    fault.onset: {uniform: [1.0, 8.0]}
    initial_error: {normal: [0.0, 0.001]}
