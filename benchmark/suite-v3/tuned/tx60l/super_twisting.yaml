# Tuned by: ftc-ros tune --law super_twisting --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-super_twisting.db --out benchmark/suite-v3/tuned/tx60l/super_twisting.yaml
# Optuna study 'super_twisting-training-b57f070bc330' in sqlite:///build/tuning/tx60l-super_twisting.db: best of 40 trials, trial 31, objective 3.727660e-05 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    super_twisting:
      c:
      - 183.61006967622384
      - 183.61006967622384
      - 183.61006967622384
      k1:
      - 53.18461611865128
      - 53.18461611865128
      - 53.18461611865128
      k2:
      - 929.9921921445242
      - 929.9921921445242
      - 929.9921921445242
