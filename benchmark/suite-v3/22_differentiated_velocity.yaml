name: differentiated_velocity
description: The paper's fault with the velocity differentiated from quantised encoder positions (an 18-bit encoder, 2.4e-5 rad per count, plus 1e-5 rad of noise) instead of measured.
study:
  seed: 322
  duration: 10.0
  set:
    sensor.enabled: true
    sensor.joint: all
    sensor.velocity: differentiated
    sensor.resolution: 2.3968e-05
    sensor.noise_sd: 1.0e-05
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    sensor.seed: {integer: [0, 10000]}
    initial_error: {normal: [0.0, 0.001]}
