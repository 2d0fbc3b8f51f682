# The paper's scenario with the real TX60L's torque limits (about 126 / 47 / 32 Nm on joints 1-3,
# conventions.md): the delivered torque saturates there. docs/reproduction.md: which laws survive.
#   ftc-ros simulate --params-file config/paper_tx60l_limits.yaml
# (Otherwise the paper's Section 4 scenario and Section 4.1 gains, as config/paper.yaml.)
# Loaded by every node (`--ros-args --params-file config/paper.yaml`) and by `ftc-ros simulate`.
# Each node declares the parameters it uses; the others are ignored by it.
/**:
  ros__parameters:
    # --- run (plant) ---------------------------------------------------------------
    control_period: 0.001        # s; torque held in between (zero-order hold)
    integration_step: 0.0001     # s; RK4 step of the plant
    duration: 20.0               # s of sim time; 0 = run until stopped
    initial_positions: [0.0, 0.0, 0.0]   # = q_d(0) of Eq. 45; velocities start at 0

    # --- uncertainty, Eq. 46: Xi_i = coulomb_i sgn(q_i) + viscous_i q_dot_i ----------
    uncertainty:
      enabled: true
      coulomb: [0.2, 0.3, 0.32]
      viscous: [0.3, 0.3, 0.2]

    # --- actuator fault, Eq. 2 / Eq. 55 on joint 2 from t = 5 s ----------------------
    # value(t) = offset + amplitude sin(omega (t - t0) + phase); t0 = 0 (absolute) or onset
    fault:
      enabled: true
      joint: joint2
      onset: 5.0
      rho:                       # loss of effectiveness: rho_2(t) = 0.5 sin(pi t)
        form: sine
        offset: 0.0
        amplitude: 0.5
        omega: 3.141592653589793
        phase: 0.0
        time_origin: absolute
      bias:                      # bias: f_2(t) = 80 sin(pi (t - 5) / 2)
        form: sine
        offset: 0.0
        amplitude: 80.0
        omega: 1.5707963267948966
        phase: 0.0
        time_origin: onset

    # --- actuators: saturation of the delivered torque -----------------------------------
    actuator:
      saturate: true
      effort_limits: [126.0, 47.0, 32.0]   # Nm; 0 = the URDF's limit

    # --- reference, Eq. 45: q_d = amplitude cos(omega t) + offset ---------------------
    trajectory:
      amplitude: [0.5, 0.3, 0.2]
      omega: 0.5
      offset: [-0.5, -0.3, -0.2]

    # --- controller ------------------------------------------------------------------
    control_law: nn_stsmc        # ftsmc | aftc_stsmc | pftc_stsmc | nn_stsmc

    ftsmc:                       # conventional fast TSMC, Eq. 47-48
      c: [0.5, 0.5, 0.5]
      d: [0.72, 0.72, 0.72]
      lam: [0.6, 0.6, 0.6]
      k1: [80.0, 80.0, 110.0]
      u_s: 0.3                   # Remark 1
      delta: 0.8                 # Remark 2
      sat_mode: clip             # clip (Eq. 54) | boundary_layer

    aftc_stsmc:                  # AFTC synchronous TSMC + extended state observer, Eq. 49-52
      psi: [2.0, 2.0, 2.0]
      alpha: [1.0, 1.0, 1.0]
      beta: [0.5, 0.5, 0.5]
      lam: [0.6, 0.6, 0.6]
      gamma: [7.0, 7.0, 7.0]     # Gamma of Eq. 50
      k1: [80.0, 80.0, 110.0]
      eso_a1: 3.0                # observer gains: not in the paper (errata.md)
      eso_a2: 3.0
      eso_a3: 1.0
      eso_eps: 0.01              # error poles at -1/eps = -100 rad/s
      u_s: 0.3
      delta: 0.8
      sat_mode: clip

    pftc_stsmc:                  # proposed PFTC synchronous TSMC, Eq. 11-20
      psi: [2.0, 2.0, 2.0]
      alpha: [0.5, 0.5, 0.5]
      beta: [0.72, 0.72, 0.72]
      lam: [0.6, 0.6, 0.6]
      k: [80.0, 80.0, 110.0]
      gamma: 0.2
      a0: 5.0
      a1: 20.0
      a2: 5.0
      u_s: 0.3
      delta: 0.8
      sat_mode: clip

    nn_stsmc:                    # proposed PFTC NN synchronous TSMC, Eq. 27-37
      psi: [2.0, 2.0, 2.0]
      alpha: [0.5, 0.5, 0.5]
      beta: [0.72, 0.72, 0.72]
      lam: [0.6, 0.6, 0.6]
      k: [80.0, 80.0, 110.0]
      eta: 0.01                  # learning rate; the weight update gain is 1/eta (errata.md)
      order: 3                   # Chebyshev T0..T3 per input: 16 weights per joint
      bound_eps: 0.05            # Eq. 29 normalisation bounds (not in the paper)
      bound_eps_dot: 0.5
      u_s: 0.3
      delta: 0.8
      sat_mode: clip
