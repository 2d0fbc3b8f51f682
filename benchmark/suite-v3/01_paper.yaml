name: paper
description: The paper's scenario (Eq. 45, 46, the Eq. 55 fault on joint 2), its onset and the bias's size drawn, and a small initial error.
study:
  seed: 301
  duration: 10.0
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    fault.bias.amplitude: {uniform: [60.0, 100.0]}
    initial_error: {normal: [0.0, 0.001]}
