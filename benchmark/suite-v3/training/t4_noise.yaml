name: train_noise
description: Training only. Encoder noise of 3e-4 rad, the velocity differentiated, the fault on joint 2 late.
study:
  seed: 404
  duration: 10.0
  set:
    trajectory.omega: 0.5
    trajectory.amplitude: [0.4, 0.5, 0.3]
    trajectory.offset: [0.0, 0.2, -0.2]
    initial_positions: [0.4, 0.7, 0.1]
    sensor.enabled: true
    sensor.joint: all
    sensor.noise_sd: 0.0003
    sensor.velocity: differentiated
  random:
    fault.onset: {uniform: [6.0, 9.0]}
    sensor.seed: {integer: [0, 10000]}
    initial_error: {normal: [0.0, 0.001]}
