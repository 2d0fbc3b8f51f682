# Tuned by: ftc-ros tune --law nn_stsmc_robust --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-nn_stsmc_robust.db --out benchmark/suite-v3/tuned/ur5/nn_stsmc_robust.yaml
# Optuna study 'nn_stsmc_robust-training-7c2af952dd68' in sqlite:///build/tuning/ur5-nn_stsmc_robust.db: best of 40 trials, trial 36, objective 3.081026e-07 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    nn_stsmc_robust:
      u_s: 0.14673733463271
      delta: 1.7159681853883844
      psi:
      - 7.150925275582487
      - 7.150925275582487
      - 7.150925275582487
      - 7.150925275582487
      - 7.150925275582487
      - 7.150925275582487
      alpha:
      - 1.2742471757195983
      - 1.2742471757195983
      - 1.2742471757195983
      - 1.2742471757195983
      - 1.2742471757195983
      - 1.2742471757195983
      beta:
      - 0.03480895240039084
      - 0.03480895240039084
      - 0.03480895240039084
      - 0.03480895240039084
      - 0.03480895240039084
      - 0.03480895240039084
      lam:
      - 0.7400330312157077
      - 0.7400330312157077
      - 0.7400330312157077
      - 0.7400330312157077
      - 0.7400330312157077
      - 0.7400330312157077
      k:
      - 81.09290613278785
      - 81.09290613278785
      - 81.09290613278785
      - 81.09290613278785
      - 81.09290613278785
      - 81.09290613278785
      eta: 0.09120256295861622
      bound_eps: 0.5385794769600402
      bound_eps_dot: 3.983237099586482
      leakage: 0.03798902955593172
      dead_zone: 0.0004453327827366566
      rate_filter: 0.005179863803495863
