name: train_ur5_fast_elbow
description: Training only. The UR5 on a faster reference (omega 0.8 rad/s, small amplitudes) with the fault on the elbow.
robot: ur5
study:
  seed: 412
  duration: 10.0
  set:
    trajectory.omega: 0.8
    trajectory.amplitude: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]
    trajectory.offset: [0.1, -1.3, 1.2, -1.4, -1.5, 0.0]
    initial_positions: [0.3, -1.1, 1.4, -1.2, -1.3, 0.2]
    fault.joint: elbow_joint
  random:
    fault.onset: {uniform: [1.0, 8.0]}
    fault.bias.amplitude: {uniform: [10.0, 30.0]}
    initial_error: {normal: [0.0, 0.001]}
