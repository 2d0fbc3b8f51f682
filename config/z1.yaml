# Unitree Z1 (6 joints; its revolute gripper locked) from example-robot-data
# (robot_description_file: z1, resolved by name), through the same code as the paper's arm. Joints the
# laws cannot use are locked (ftc_ros/arm/model.py: the controlled joints are the revolute joints that no
# <mimic> ties and whose name does not say finger or gripper). The paper's scenario shape on it: Eq. 45
# around a pose inside the joint limits, Eq. 46, an Eq. 55-shaped fault on joint 2 within the arm's effort
# limits. Gains: the tuner's on this scenario, `ftc-ros tune --robot z1 --law LAW --trials 12
# --duration 8` for each law, started (trial 0) from config/ur5.yaml's tuned gains (one value for all joints), with PFTC's a0, a1, a2 divided by 100 and
# delta 5, and NN's eta multiplied by 300 and its bounds by 10: anything nearer the paper's diverges on the
# Z1's wrist (joint 6: 7.6e-4 kg m^2; docs/studies.md). The NN law stays finite but tracks poorly.
#   ftc-ros simulate --robot z1      ftc-ros experiment --robot z1 --out runs-z1
/**:
  ros__parameters:
    control_period: 0.001
    integration_step: 0.0001
    duration: 20.0
    initial_positions: [0.0, 1.0, -1.0, 0.0, 0.0, 0.0]
    uncertainty:
      enabled: true
      coulomb: [0.5, 0.5, 0.3, 0.1, 0.1, 0.1]
      viscous: [0.3, 0.3, 0.2, 0.1, 0.1, 0.1]
    fault:
      enabled: true
      joint: joint2
      onset: 5.0
      rho: {form: sine, offset: 0.0, amplitude: 0.3, omega: 3.141592653589793, phase: 0.0,
        time_origin: absolute}
      bias: {form: sine, offset: 0.0, amplitude: 15, omega: 1.5707963267948966,
        phase: 0.0, time_origin: onset}
    trajectory:
      amplitude: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]
      omega: 0.5
      offset: [-0.2, 0.8, -1.2, -0.2, -0.2, -0.2]
    control_law: nn_stsmc
    ftsmc:
      c: [0.5984089503870101]
      d: [0.5132728854480285]
      lam: [0.8093925807102698]
      k1: [1237.0638231452465]
      u_s: 1.3409075943848194
      delta: 0.7775427194337903
      sat_mode: clip
    aftc_stsmc:
      psi: [2.0]
      alpha: [1.0]
      beta: [0.5]
      lam: [0.6]
      gamma: [7.0]
      k1: [80.0]
      eso_a1: 3.0
      eso_a2: 3.0
      eso_a3: 1.0
      eso_eps: 0.01
      u_s: 0.3
      delta: 0.8
      sat_mode: clip
    pftc_stsmc:
      psi: [13.062656011368153]
      alpha: [0.1551158860722479]
      beta: [1.1238525966108601]
      lam: [0.8892266789919265]
      k: [359.41991145983786]
      gamma: 0.4013650077467497
      a0: 0.052726916236766515
      a1: 0.027145360142392258
      a2: 0.015515889068705142
      u_s: 0.0721384136802496
      delta: 5.0
      sat_mode: clip
    nn_stsmc:
      psi: [2.8045431861213133]
      alpha: [3.8436747922092316]
      beta: [0.26980354574896065]
      lam: [0.8147243243631104]
      k: [26.29221485574974]
      eta: 19.720770908445107
      order: 3
      bound_eps: 1.8704057206264175
      bound_eps_dot: 13.330560947757299
      u_s: 0.21672962825350034
      delta: 0.22648843329314958
      sat_mode: clip
    # the robustified variants start from their base law's gains here (their own settings: defaults)
    aftc_stsmc_aw:
      psi: [2.0]
      alpha: [1.0]
      beta: [0.5]
      lam: [0.6]
      gamma: [7.0]
      k1: [80.0]
      eso_a1: 3.0
      eso_a2: 3.0
      eso_a3: 1.0
      eso_eps: 0.01
      u_s: 0.3
      delta: 0.8
      sat_mode: clip
    nn_stsmc_robust:
      psi: [2.8045431861213133]
      alpha: [3.8436747922092316]
      beta: [0.26980354574896065]
      lam: [0.8147243243631104]
      k: [26.29221485574974]
      eta: 19.720770908445107
      order: 3
      bound_eps: 1.8704057206264175
      bound_eps_dot: 13.330560947757299
      u_s: 0.21672962825350034
      delta: 0.22648843329314958
      sat_mode: clip
    robot_description_file: z1
