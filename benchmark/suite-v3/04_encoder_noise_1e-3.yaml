name: encoder_noise_1e-3
description: The paper's fault with 1e-3 rad of Gaussian encoder noise on every joint (the velocity differentiated from the noisy positions, sqrt(2)/Ts times the noise); onset and the noise seed drawn.
study:
  seed: 304
  duration: 10.0
  set:
    sensor.enabled: true
    sensor.joint: all
    sensor.noise_sd: 0.001
    sensor.velocity: differentiated   # the velocity an encoder alone gives: (q_k - q_k-1) / Ts
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    sensor.seed: {integer: [0, 10000]}
    initial_error: {normal: [0.0, 0.001]}
