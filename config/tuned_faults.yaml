# The paper's scenario with each law's gains tuned by `ftc-ros tune --trials 20 --scenarios 4 --seed 1
# --duration 10` against four fault draws (docs/studies.md; scripts/studies makes it).
#   ftc-ros simulate --params-file config/tuned_faults.yaml
/**:
  ros__parameters:
    control_period: 0.001
    integration_step: 0.0001
    duration: 20.0
    initial_positions:
    - 0.0
    - 0.0
    - 0.0
    uncertainty:
      enabled: true
      coulomb:
      - 0.2
      - 0.3
      - 0.32
      viscous:
      - 0.3
      - 0.3
      - 0.2
    fault:
      enabled: true
      joint: joint2
      onset: 5.0
      rho:
        form: sine
        offset: 0.0
        amplitude: 0.5
        omega: 3.141592653589793
        phase: 0.0
        time_origin: absolute
      bias:
        form: sine
        offset: 0.0
        amplitude: 80.0
        omega: 1.5707963267948966
        phase: 0.0
        time_origin: onset
    trajectory:
      amplitude:
      - 0.5
      - 0.3
      - 0.2
      omega: 0.5
      offset:
      - -0.5
      - -0.3
      - -0.2
    control_law: nn_stsmc
    ftsmc:
      c:
      - 1.3094993601099834
      - 1.3094993601099834
      - 1.3094993601099834
      d:
      - 0.8428376964503147
      - 0.8428376964503147
      - 0.8428376964503147
      lam:
      - 0.19378472545113984
      - 0.19378472545113984
      - 0.19378472545113984
      k1:
      - 337.454031120752
      - 337.454031120752
      - 463.999292791034
      u_s: 0.587788865940747
      delta: 0.48512742896524275
      sat_mode: clip
    aftc_stsmc:
      psi:
      - 2.0
      - 2.0
      - 2.0
      alpha:
      - 1.0
      - 1.0
      - 1.0
      beta:
      - 0.5
      - 0.5
      - 0.5
      lam:
      - 0.6
      - 0.6
      - 0.6
      gamma:
      - 7.0
      - 7.0
      - 7.0
      k1:
      - 80.0
      - 80.0
      - 110.0
      eso_a1: 3.0
      eso_a2: 3.0
      eso_a3: 1.0
      eso_eps: 0.05
      u_s: 0.3
      delta: 0.8
      sat_mode: clip
    pftc_stsmc:
      psi:
      - 0.3097477828244862
      - 0.3097477828244862
      - 0.3097477828244862
      alpha:
      - 1.624908595669305
      - 1.624908595669305
      - 1.624908595669305
      beta:
      - 5.592385669586472
      - 5.592385669586472
      - 5.592385669586472
      lam:
      - 0.3508822537482719
      - 0.3508822537482719
      - 0.3508822537482719
      k:
      - 113.20585286185816
      - 113.20585286185816
      - 155.65804768505498
      gamma: 0.41875317712049914
      a0: 5.641466704554419
      a1: 8.675455860532546
      a2: 1.452817310705878
      u_s: 0.11414865478771301
      delta: 0.46499913521251934
      sat_mode: clip
    nn_stsmc:
      psi:
      - 0.5826481465019888
      - 0.5826481465019888
      - 0.5826481465019888
      alpha:
      - 4.25601559659104
      - 4.25601559659104
      - 4.25601559659104
      beta:
      - 0.6743932385108153
      - 0.6743932385108153
      - 0.6743932385108153
      lam:
      - 0.5569023677927798
      - 0.5569023677927798
      - 0.5569023677927798
      k:
      - 519.7306997752327
      - 519.7306997752327
      - 714.6297121909449
      eta: 0.0012236104565156443
      order: 3
      bound_eps: 0.0103594792364479
      bound_eps_dot: 0.24672191669696278
      u_s: 0.36347635715142385
      delta: 0.08394157522755796
      sat_mode: clip
