# Tuned by: ftc-ros tune --law aftc_stsmc_aw --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-aftc_stsmc_aw.db --out benchmark/suite-v3/tuned/ur5/aftc_stsmc_aw.yaml
# Optuna study 'aftc_stsmc_aw-training-e1f0d100c79a' in sqlite:///build/tuning/ur5-aftc_stsmc_aw.db: best of 40 trials, trial 0, objective 7.563225e-09 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: aftc_stsmc_aw.eso_eps (low)
/**:
  ros__parameters:
    aftc_stsmc_aw:
      u_s: 0.3
      delta: 0.8
      psi:
      - 2.0
      - 2.0
      - 2.0
      - 2.0
      - 2.0
      - 2.0
      alpha:
      - 1.0
      - 1.0
      - 1.0
      - 1.0
      - 1.0
      - 1.0
      beta:
      - 0.5
      - 0.5
      - 0.5
      - 0.5
      - 0.5
      - 0.5
      lam:
      - 0.6
      - 0.6
      - 0.6
      - 0.6
      - 0.6
      - 0.6
      gamma:
      - 7.0
      - 7.0
      - 7.0
      - 7.0
      - 7.0
      - 7.0
      k1:
      - 80.0
      - 80.0
      - 80.0
      - 80.0
      - 80.0
      - 80.0
      eso_a1: 3.0
      eso_a2: 3.0
      eso_a3: 1.0
      eso_eps: 0.01
