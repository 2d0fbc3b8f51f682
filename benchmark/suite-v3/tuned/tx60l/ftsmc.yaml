# Tuned by: ftc-ros tune --law ftsmc --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-ftsmc.db --out benchmark/suite-v3/tuned/tx60l/ftsmc.yaml
# Optuna study 'ftsmc-training-e5acd739630c' in sqlite:///build/tuning/tx60l-ftsmc.db: best of 40 trials, trial 39, objective 2.475063e-04 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    ftsmc:
      u_s: 1.7657622087317262
      delta: 2.3597713682762573
      c:
      - 4.2095658397814075
      - 4.2095658397814075
      - 4.2095658397814075
      d:
      - 4.213439200749908
      - 4.213439200749908
      - 4.213439200749908
      lam:
      - 0.3936313996585347
      - 0.3936313996585347
      - 0.3936313996585347
      k1:
      - 459.57212369545095
      - 459.57212369545095
      - 631.9116700812451
