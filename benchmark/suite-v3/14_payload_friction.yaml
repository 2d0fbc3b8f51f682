name: payload_friction
description: Model mismatch - a payload the laws do not know (the last link's mass and inertia +50 %, payload_scale 1.5) and the friction of Eq. 46 three times the paper's, with the paper's fault; onset drawn.
study:
  seed: 314
  duration: 10.0
  set:
    payload_scale: 1.5
    uncertainty.coulomb: [0.6, 0.9, 0.96]    # Eq. 46's, times 3
    uncertainty.viscous: [0.9, 0.9, 0.6]
  random:
    fault.onset: {uniform: [3.0, 6.0]}
    initial_error: {normal: [0.0, 0.001]}
