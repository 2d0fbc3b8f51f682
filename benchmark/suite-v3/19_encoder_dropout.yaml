name: encoder_dropout
description: The paper's fault with samples of every encoder lost (the controller keeps the last), the loss rate and its seed drawn.
study:
  seed: 319
  duration: 10.0
  set:
    sensor.enabled: true
    sensor.joint: all
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    sensor.dropout: {uniform: [0.05, 0.3]}
    sensor.seed: {integer: [0, 10000]}
    initial_error: {normal: [0.0, 0.001]}
