name: train_panda_loe_joint6
description: Training only. The Panda with a constant loss of effectiveness on joint 6 at another pose (omega 0.6 rad/s).
robot: panda
study:
  seed: 423
  duration: 10.0
  set:
    trajectory.omega: 0.6
    trajectory.amplitude: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2]
    trajectory.offset: [-0.1, -0.9, 0.0, -2.5, 0.0, 1.4, 0.6]
    initial_positions: [0.1, -0.7, 0.2, -2.3, 0.2, 1.6, 0.8]
    fault.joint: panda_joint6
    fault.rho.form: constant
    fault.bias.form: constant
    fault.bias.offset: 0.0
  random:
    fault.rho.offset: {uniform: [0.3, 0.9]}
    fault.onset: {uniform: [1.0, 8.0]}
    initial_error: {normal: [0.0, 0.001]}
