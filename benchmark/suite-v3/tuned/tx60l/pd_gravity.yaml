# Tuned by: ftc-ros tune --law pd_gravity --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-pd_gravity.db --out benchmark/suite-v3/tuned/tx60l/pd_gravity.yaml
# Optuna study 'pd_gravity-training-a113d66f3369' in sqlite:///build/tuning/tx60l-pd_gravity.db: best of 40 trials, trial 22, objective 1.138110e-05 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    pd_gravity:
      kp:
      - 56051.557441573976
      - 56051.557441573976
      - 56051.557441573976
      kd:
      - 81.49151898044597
      - 81.49151898044597
      - 81.49151898044597
