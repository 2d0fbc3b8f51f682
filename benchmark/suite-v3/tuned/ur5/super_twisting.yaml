# Tuned by: ftc-ros tune --law super_twisting --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-super_twisting.db --out benchmark/suite-v3/tuned/ur5/super_twisting.yaml
# Optuna study 'super_twisting-training-7c3be752a50e' in sqlite:///build/tuning/ur5-super_twisting.db: best of 40 trials, trial 37, objective 3.308940e-09 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    super_twisting:
      c:
      - 370.34288957979413
      - 370.34288957979413
      - 370.34288957979413
      - 370.34288957979413
      - 370.34288957979413
      - 370.34288957979413
      k1:
      - 35.400221233681926
      - 35.400221233681926
      - 35.400221233681926
      - 35.400221233681926
      - 35.400221233681926
      - 35.400221233681926
      k2:
      - 520.0414792364961
      - 520.0414792364961
      - 520.0414792364961
      - 520.0414792364961
      - 520.0414792364961
      - 520.0414792364961
