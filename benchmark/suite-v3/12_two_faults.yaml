name: two_faults
description: Two simultaneous faults on different joints - the paper's Eq. 55 fault on joint 2 and a loss of effectiveness with a bias on joint 3 (fault2.*), each with its own drawn onset and size.
study:
  seed: 312
  duration: 10.0
  set:
    fault2.enabled: true
    fault2.joint: joint3
    fault2.rho.form: constant
    fault2.bias.form: sine
    fault2.bias.omega: 3.141592653589793
    fault2.bias.time_origin: onset
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    fault2.onset: {uniform: [3.0, 6.0]}
    fault2.rho.offset: {uniform: [0.2, 0.5]}
    fault2.bias.amplitude: {uniform: [10.0, 30.0]}
    initial_error: {normal: [0.0, 0.001]}
