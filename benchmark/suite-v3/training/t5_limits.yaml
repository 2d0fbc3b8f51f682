name: train_limits
description: Training only. Feasible torque limits (150 / 120 / 40 Nm, actuator.saturate) with a smaller bias on joint 2.
study:
  seed: 405
  duration: 10.0
  set:
    actuator.saturate: true
    actuator.effort_limits: [150.0, 120.0, 40.0]
    aftc_stsmc_aw.torque_limit: [150.0, 120.0, 40.0]   # the anti-windup variant is told the limits, as in the suite
    trajectory.omega: 0.6
    trajectory.amplitude: [0.4, 0.3, 0.3]
    trajectory.offset: [0.0, -0.2, 0.4]
    initial_positions: [0.4, 0.1, 0.7]
  random:
    fault.onset: {uniform: [1.0, 8.0]}
    fault.bias.amplitude: {uniform: [10.0, 40.0]}
    initial_error: {normal: [0.0, 0.001]}
