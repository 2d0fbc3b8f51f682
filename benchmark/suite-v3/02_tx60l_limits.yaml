name: tx60l_limits
description: The paper's fault within the real TX60L's torque limits (126 / 47 / 32 Nm, actuator.saturate), onset and bias drawn. The Table 1 arm needs more than these limits to follow Eq. 45 even without a fault, so every law loses the arm here (docs/world.md).
study:
  seed: 302
  duration: 10.0
  set:
    actuator.saturate: true
    actuator.effort_limits: [126.0, 47.0, 32.0]
    aftc_stsmc_aw.torque_limit: [126.0, 47.0, 32.0]   # the anti-windup variant is told the limits
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    fault.bias.amplitude: {uniform: [20.0, 40.0]}
    initial_error: {normal: [0.0, 0.001]}
