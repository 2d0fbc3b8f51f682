name: loss_of_effectiveness
description: A large constant loss of effectiveness on joint 2 (rho 0.7-0.9, no bias) from a drawn onset.
study:
  seed: 307
  duration: 10.0
  set:
    fault.rho.form: constant
    fault.bias.form: constant
    fault.bias.offset: 0.0
  random:
    fault.rho.offset: {uniform: [0.7, 0.9]}
    fault.onset: {uniform: [3.0, 6.0]}
    initial_error: {normal: [0.0, 0.001]}
