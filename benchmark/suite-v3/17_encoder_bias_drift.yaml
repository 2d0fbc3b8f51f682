name: encoder_bias_drift
description: No actuator fault; joint 2's encoder gains a bias and a drift from a drawn onset (the controller tracks what it measures, the truth is scored).
study:
  seed: 317
  duration: 10.0
  set:
    fault.enabled: false
    sensor.enabled: true
    sensor.joint: joint2
  random:
    sensor.onset: {uniform: [3.0, 6.0]}
    sensor.bias: {uniform: [0.002, 0.01]}
    sensor.drift: {uniform: [0.0, 0.002]}
    initial_error: {normal: [0.0, 0.001]}
