# Tuned by: ftc-ros tune --law aftc_stsmc_aw --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-aftc_stsmc_aw.db --out benchmark/suite-v3/tuned/tx60l/aftc_stsmc_aw.yaml
# Optuna study 'aftc_stsmc_aw-training-426830aaaa97' in sqlite:///build/tuning/tx60l-aftc_stsmc_aw.db: best of 40 trials, trial 30, objective 2.865358e-05 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    aftc_stsmc_aw:
      u_s: 1.2489318772016835
      delta: 4.814789243850036
      psi:
      - 13.22329081778597
      - 13.22329081778597
      - 13.22329081778597
      alpha:
      - 0.31791829842428776
      - 0.31791829842428776
      - 0.31791829842428776
      beta:
      - 0.14665065634656324
      - 0.14665065634656324
      - 0.14665065634656324
      lam:
      - 0.9164605211593877
      - 0.9164605211593877
      - 0.9164605211593877
      gamma:
      - 6.4527590201724365
      - 6.4527590201724365
      - 6.4527590201724365
      k1:
      - 522.5164006499938
      - 522.5164006499938
      - 718.4600508937415
      eso_a1: 5.875830593788973
      eso_a2: 4.284452759285142
      eso_a3: 0.24914404315376024
      eso_eps: 0.006305988777682218
