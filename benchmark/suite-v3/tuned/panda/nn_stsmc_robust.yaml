# Tuned by: ftc-ros tune --law nn_stsmc_robust --robot panda --training benchmark/suite-v3/training/panda --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-nn_stsmc_robust.db --out benchmark/suite-v3/tuned/panda/nn_stsmc_robust.yaml
# Optuna study 'nn_stsmc_robust-training-5dfef11c1bd9' in sqlite:///build/tuning/panda-nn_stsmc_robust.db: best of 40 trials, trial 28, objective 1.157732e-07 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    nn_stsmc_robust:
      u_s: 0.15427413854904035
      delta: 1.6612895177801936
      psi:
      - 4.406534942099957
      - 4.406534942099957
      - 4.406534942099957
      - 4.406534942099957
      - 4.406534942099957
      - 4.406534942099957
      - 4.406534942099957
      alpha:
      - 11.162611576492347
      - 11.162611576492347
      - 11.162611576492347
      - 11.162611576492347
      - 11.162611576492347
      - 11.162611576492347
      - 11.162611576492347
      beta:
      - 0.13274843265769928
      - 0.13274843265769928
      - 0.13274843265769928
      - 0.13274843265769928
      - 0.13274843265769928
      - 0.13274843265769928
      - 0.13274843265769928
      lam:
      - 0.7810724111933612
      - 0.7810724111933612
      - 0.7810724111933612
      - 0.7810724111933612
      - 0.7810724111933612
      - 0.7810724111933612
      - 0.7810724111933612
      k:
      - 54.60750283449965
      - 54.60750283449965
      - 54.60750283449965
      - 54.60750283449965
      - 54.60750283449965
      - 54.60750283449965
      - 54.60750283449965
      eta: 0.4700018896891705
      bound_eps: 0.11809731894897015
      bound_eps_dot: 3.2652631255812463
      leakage: 0.05249012175115452
      dead_zone: 0.0005716997460561173
      rate_filter: 0.0015597983028195928
