name: free_joint
description: Joint 3 swings free from a drawn onset (fault.kind free, no torque at all); the arm cannot track it, so joints 1 and 2 are scored.
score_exclude: [joint3]
study:
  seed: 315
  duration: 10.0
  set:
    fault.kind: free
    fault.joint: joint3
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    initial_error: {normal: [0.0, 0.001]}
