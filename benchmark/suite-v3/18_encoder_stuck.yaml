name: encoder_stuck
description: No actuator fault; joint 2's encoder sticks at its value from a drawn onset.
study:
  seed: 318
  duration: 10.0
  set:
    fault.enabled: false
    sensor.enabled: true
    sensor.joint: joint2
    sensor.stuck: true
  random:
    sensor.onset: {uniform: [3.0, 6.0]}
    initial_error: {normal: [0.0, 0.001]}
