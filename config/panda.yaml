# Franka Emika Panda (7 joints; its two prismatic fingers, one a <mimic>, locked) from example-robot-data
# (robot_description_file: panda, resolved by name), through the same code as the paper's arm. Joints the
# laws cannot use are locked (ftc_ros/arm/model.py: the controlled joints are the revolute joints that no
# <mimic> ties and whose name does not say finger or gripper). The paper's scenario shape on it: Eq. 45
# around a pose inside the joint limits, Eq. 46, an Eq. 55-shaped fault on joint 2 within the arm's effort
# limits. Gains: the tuner's on this scenario, `ftc-ros tune --robot panda --law LAW --trials 12
# --duration 8` for each law, started (trial 0) from config/ur5.yaml's tuned gains (one value for all joints), with PFTC's a0, a1, a2 divided by 10 and
# NN's eta multiplied by 10: the paper's gains and UR5's as they are make both proposed laws diverge on the
# Panda's light wrist (joint 7: 6.7e-3 kg m^2), because their robust term (Eq. 19) and the network's
# estimate are torques, not scaled by M(q) (docs/studies.md).
#   ftc-ros simulate --robot panda      ftc-ros experiment --robot panda --out runs-panda
/**:
  ros__parameters:
    control_period: 0.001
    integration_step: 0.0001
    duration: 20.0
    initial_positions: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
    uncertainty:
      enabled: true
      coulomb: [0.5, 0.5, 0.5, 0.5, 0.1, 0.1, 0.1]
      viscous: [0.3, 0.3, 0.3, 0.3, 0.1, 0.1, 0.1]
    fault:
      enabled: true
      joint: panda_joint2
      onset: 5.0
      rho: {form: sine, offset: 0.0, amplitude: 0.3, omega: 3.141592653589793, phase: 0.0,
        time_origin: absolute}
      bias: {form: sine, offset: 0.0, amplitude: 20, omega: 1.5707963267948966,
        phase: 0.0, time_origin: onset}
    trajectory:
      amplitude: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2]
      omega: 0.5
      offset: [-0.2, -0.985, -0.2, -2.556, -0.2, 1.371, 0.585]
    control_law: nn_stsmc
    ftsmc:
      c: [0.10787306836334126]
      d: [0.12298550739748557]
      lam: [0.11450741520521193]
      k1: [602.4064319124756]
      u_s: 0.6697362415789277
      delta: 2.1486417716904156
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
      psi: [116.73338018612019]
      alpha: [0.3148631958748742]
      beta: [0.18434292270109987]
      lam: [0.3158156551125037]
      k: [259.53543746994603]
      gamma: 0.2240905769445953
      a0: 0.30867761855441644
      a1: 0.06073961253406488
      a2: 0.022023162852991312
      u_s: 0.19567125200434698
      delta: 0.0758463792789937
      sat_mode: clip
    nn_stsmc:
      psi: [2.8045431861213133]
      alpha: [3.8436747922092316]
      beta: [0.26980354574896065]
      lam: [0.8147243243631104]
      k: [26.29221485574974]
      eta: 0.6573590302815036
      order: 3
      bound_eps: 0.18704057206264174
      bound_eps_dot: 1.33305609477573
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
      eta: 0.6573590302815036
      order: 3
      bound_eps: 0.18704057206264174
      bound_eps_dot: 1.33305609477573
      u_s: 0.21672962825350034
      delta: 0.22648843329314958
      sat_mode: clip
    robot_description_file: panda
