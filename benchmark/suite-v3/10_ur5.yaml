name: ur5
description: The UR5 (6 joints, config/ur5.yaml) with an Eq. 55-shaped fault on the shoulder-lift joint, onset and bias drawn.
robot: ur5
study:
  seed: 310
  duration: 10.0
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    fault.bias.amplitude: {uniform: [20.0, 40.0]}
    initial_error: {normal: [0.0, 0.001]}
