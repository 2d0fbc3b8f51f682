# Tuned by: ftc-ros tune --law aftc_stsmc_aw --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-aftc_stsmc_aw.db --out benchmark/suite-v3/tuned/tx60l/aftc_stsmc_aw.yaml
# Optuna study 'aftc_stsmc_aw-training-bf9f9f8b1a1c' in sqlite:///build/tuning/tx60l-aftc_stsmc_aw.db: best of 40 trials, trial 0, objective 1.175250e-04 (mean MSE sum over 10 scenario(s), rad^2)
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
      eso_eps: 0.01
      torque_limit:
      - 1000000000.0
      - 1000000000.0
      - 1000000000.0
