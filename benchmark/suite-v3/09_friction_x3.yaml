name: friction_x3
description: Model mismatch - the friction of Eq. 46 three to four times the paper's (uncertainty.scale drawn) with the paper's fault. The payload +50 % is in scenario payload_friction.
study:
  seed: 309
  duration: 10.0
  random:
    uncertainty.scale: {uniform: [3.0, 4.0]}
    fault.onset: {uniform: [3.0, 6.0]}
    initial_error: {normal: [0.0, 0.001]}
