name: loe_ramp
description: A loss of effectiveness on joint 2 ramping from 0 to 90 % (fault.rho.form ramp) over a drawn time from a drawn onset, no bias.
study:
  seed: 313
  duration: 10.0
  set:
    fault.rho.form: ramp
    fault.rho.offset: 0.0
    fault.rho.amplitude: 0.9
    fault.rho.time_origin: onset
    fault.bias.form: constant
    fault.bias.offset: 0.0
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    fault.rho.ramp_time: {uniform: [1.0, 3.0]}
    initial_error: {normal: [0.0, 0.001]}
