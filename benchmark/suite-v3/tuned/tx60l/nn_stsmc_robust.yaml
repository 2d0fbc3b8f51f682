# Tuned by: ftc-ros tune --law nn_stsmc_robust --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-nn_stsmc_robust.db --out benchmark/suite-v3/tuned/tx60l/nn_stsmc_robust.yaml
# Optuna study 'nn_stsmc_robust-training-1087f75060c5' in sqlite:///build/tuning/tx60l-nn_stsmc_robust.db: best of 40 trials, trial 27, objective 6.353634e-05 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    nn_stsmc_robust:
      u_s: 1.11770685883986
      delta: 0.5143162904816279
      psi:
      - 17.87906095868281
      - 17.87906095868281
      - 17.87906095868281
      alpha:
      - 0.5700090024778509
      - 0.5700090024778509
      - 0.5700090024778509
      beta:
      - 0.08921524104849113
      - 0.08921524104849113
      - 0.08921524104849113
      lam:
      - 0.4337308969157474
      - 0.4337308969157474
      - 0.4337308969157474
      k:
      - 76.91824576008506
      - 76.91824576008506
      - 105.76258792011694
      eta: 0.04127317236023902
      bound_eps: 0.013425881464233642
      bound_eps_dot: 0.9447546530574775
      leakage: 0.12442936999161995
      dead_zone: 0.005737445416470754
      rate_filter: 0.0014035598998147635
