# A 6-joint arm through the same code (docs/studies.md): Universal Robots UR5 from the
# example-robot-data package (robot_description_file: ur5, resolved by name; any URDF path works too).
# The paper's scenario shape on it: Eq. 45 around a non-singular pose, Eq. 46, an Eq. 55-shaped fault on
# the shoulder-lift joint within the UR5's 150 Nm limits. Gains: the paper's, one value per joint; the
# tuned ones are written by `ftc-ros tune --robot ur5 ...` (docs/studies.md).
#   ftc-ros simulate --robot ur5      ftc-ros experiment --robot ur5 --out runs-ur5
/**:
  ros__parameters:
    control_period: 0.001
    integration_step: 0.0001
    duration: 20.0
    initial_positions: [0.0, -1.2, 1.4, -1.5, -1.57, 0.0]
    uncertainty:
      enabled: true
      coulomb: [0.5, 0.5, 0.4, 0.1, 0.1, 0.1]
      viscous: [0.3, 0.3, 0.3, 0.1, 0.1, 0.1]
    fault:
      enabled: true
      joint: shoulder_lift_joint
      onset: 5.0
      rho: {form: sine, offset: 0.0, amplitude: 0.3, omega: 3.141592653589793, phase: 0.0,
        time_origin: absolute}
      bias: {form: sine, offset: 0.0, amplitude: 30.0, omega: 1.5707963267948966,
        phase: 0.0, time_origin: onset}
    trajectory:
      amplitude: [0.3, 0.3, 0.3, 0.2, 0.2, 0.2]
      omega: 0.5
      offset: [-0.3, -1.5, 1.0999999999999999, -1.7, -1.77, -0.2]
    control_law: nn_stsmc
    ftsmc:
      c: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
      d: [0.72, 0.72, 0.72, 0.72, 0.72, 0.72]
      lam: [0.6, 0.6, 0.6, 0.6, 0.6, 0.6]
      k1: [80.0, 80.0, 80.0, 80.0, 80.0, 80.0]
      u_s: 0.3
      delta: 0.8
      sat_mode: clip
    aftc_stsmc:
      psi: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
      alpha: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
      beta: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
      lam: [0.6, 0.6, 0.6, 0.6, 0.6, 0.6]
      gamma: [7.0, 7.0, 7.0, 7.0, 7.0, 7.0]
      k1: [80.0, 80.0, 80.0, 80.0, 80.0, 80.0]
      eso_a1: 3.0
      eso_a2: 3.0
      eso_a3: 1.0
      eso_eps: 0.01
      u_s: 0.3
      delta: 0.8
      sat_mode: clip
    pftc_stsmc:
      psi: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
      alpha: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
      beta: [0.72, 0.72, 0.72, 0.72, 0.72, 0.72]
      lam: [0.6, 0.6, 0.6, 0.6, 0.6, 0.6]
      k: [80.0, 80.0, 80.0, 80.0, 80.0, 80.0]
      gamma: 0.2
      a0: 5.0
      a1: 20.0
      a2: 5.0
      u_s: 0.3
      delta: 0.8
      sat_mode: clip
    nn_stsmc:
      psi: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
      alpha: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
      beta: [0.72, 0.72, 0.72, 0.72, 0.72, 0.72]
      lam: [0.6, 0.6, 0.6, 0.6, 0.6, 0.6]
      k: [80.0, 80.0, 80.0, 80.0, 80.0, 80.0]
      eta: 0.01
      order: 3
      bound_eps: 0.05
      bound_eps_dot: 0.5
      u_s: 0.3
      delta: 0.8
      sat_mode: clip
    robot_description_file: ur5
