name: state_delay_2ms
description: The paper's fault with the controller seeing every state 2 ms late (link.state_delay_periods 2, lockstep); onset drawn.
study:
  seed: 305
  duration: 10.0
  set:
    link.state_delay_periods: 2
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    initial_error: {normal: [0.0, 0.001]}
