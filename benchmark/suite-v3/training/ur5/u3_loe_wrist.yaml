name: train_ur5_loe_wrist
description: Training only. The UR5 with a constant loss of effectiveness on wrist 1 at another pose (omega 0.6 rad/s).
robot: ur5
study:
  seed: 413
  duration: 10.0
  set:
    trajectory.omega: 0.6
    trajectory.amplitude: [0.25, 0.25, 0.25, 0.25, 0.25, 0.25]
    trajectory.offset: [-0.1, -1.6, 1.0, -1.8, -1.7, -0.1]
    initial_positions: [0.15, -1.35, 1.25, -1.55, -1.45, 0.15]
    fault.joint: wrist_1_joint
    fault.rho.form: constant
    fault.bias.form: constant
    fault.bias.offset: 0.0
  random:
    fault.rho.offset: {uniform: [0.3, 0.9]}
    fault.onset: {uniform: [1.0, 8.0]}
    initial_error: {normal: [0.0, 0.001]}
