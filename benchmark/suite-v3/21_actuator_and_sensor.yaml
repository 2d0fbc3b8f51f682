name: actuator_and_sensor
description: The paper's actuator fault on joint 2 and, from its onset, a bias of joint 3's encoder, together.
study:
  seed: 321
  duration: 10.0
  set:
    sensor.enabled: true
    sensor.joint: joint3
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    sensor.onset: {uniform: [3.0, 6.0]}
    sensor.bias: {uniform: [0.002, 0.01]}
    initial_error: {normal: [0.0, 0.001]}
