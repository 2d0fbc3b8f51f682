# Tuned by: ftc-ros tune --law ndob_ct --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-ndob_ct.db --out benchmark/suite-v3/tuned/tx60l/ndob_ct.yaml
# Optuna study 'ndob_ct-training-4744f3356531' in sqlite:///build/tuning/tx60l-ndob_ct.db: best of 40 trials, trial 32, objective 8.554124e-06 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    ndob_ct:
      kp:
      - 9638.871140439483
      - 9638.871140439483
      - 9638.871140439483
      kd:
      - 119.19153989465187
      - 119.19153989465187
      - 119.19153989465187
      c: 48.808684319280076
