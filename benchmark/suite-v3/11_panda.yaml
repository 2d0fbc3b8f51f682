name: panda
description: The Franka Panda (7 joints, fingers locked, config/panda.yaml) with an Eq. 55-shaped fault on joint 2, onset and bias drawn.
robot: panda
study:
  seed: 311
  duration: 10.0
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    fault.bias.amplitude: {uniform: [10.0, 25.0]}
    initial_error: {normal: [0.0, 0.001]}
