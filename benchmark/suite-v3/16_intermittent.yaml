name: intermittent
description: The paper's fault on joint 2, acting only in on/off windows (a loose connector) of a drawn period and duty from a drawn onset.
study:
  seed: 316
  duration: 10.0
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    fault.intermittent.period: {uniform: [0.2, 2.0]}
    fault.intermittent.duty: {uniform: [0.2, 0.8]}
    initial_error: {normal: [0.0, 0.001]}
