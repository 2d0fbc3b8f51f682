name: saturation_feasible
description: Torque limits a fault-free run meets but can track within (126 / 100 / 32 Nm, actuator.saturate; the fault-free arm needs about 70 Nm on joint 2), with the paper's fault, its bias drawn, which drives joint 2 into saturation.
study:
  seed: 320
  duration: 10.0
  set:
    actuator.saturate: true
    actuator.effort_limits: [126.0, 100.0, 32.0]
    aftc_stsmc_aw.torque_limit: [126.0, 100.0, 32.0]   # the anti-windup variant is told the limits
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    fault.bias.amplitude: {uniform: [20.0, 60.0]}
    initial_error: {normal: [0.0, 0.001]}
