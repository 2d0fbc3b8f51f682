# Tuned by: ftc-ros tune --law computed_torque --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-computed_torque.db --out benchmark/suite-v3/tuned/tx60l/computed_torque.yaml
# Optuna study 'computed_torque-training-7bd070cc9b1b' in sqlite:///build/tuning/tx60l-computed_torque.db: best of 40 trials, trial 39, objective 9.109244e-05 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: computed_torque.kp (high), computed_torque.kd (high)
/**:
  ros__parameters:
    computed_torque:
      kp:
      - 35254.258496208924
      - 35254.258496208924
      - 35254.258496208924
      kd:
      - 91.30443892451063
      - 91.30443892451063
      - 91.30443892451063
