name: locked_joint
description: Joint 3 locked by its brake from a drawn onset (fault.kind locked); the arm cannot track it, so joints 1 and 2 are scored.
score_exclude: [joint3]
study:
  seed: 308
  duration: 10.0
  set:
    fault.kind: locked
    fault.joint: joint3
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    initial_error: {normal: [0.0, 0.001]}
