# Tuned by: ftc-ros tune --law ftsmc --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-ftsmc.db --out benchmark/suite-v3/tuned/ur5/ftsmc.yaml
# Optuna study 'ftsmc-training-44a6a5777356' in sqlite:///build/tuning/ur5-ftsmc.db: best of 40 trials, trial 35, objective 2.167678e-07 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: ftsmc.c (high)
/**:
  ros__parameters:
    ftsmc:
      u_s: 0.9175959807359365
      delta: 2.8221476758322512
      c:
      - 1.0012879342695349
      - 1.0012879342695349
      - 1.0012879342695349
      - 1.0012879342695349
      - 1.0012879342695349
      - 1.0012879342695349
      d:
      - 0.2757296966601272
      - 0.2757296966601272
      - 0.2757296966601272
      - 0.2757296966601272
      - 0.2757296966601272
      - 0.2757296966601272
      lam:
      - 0.32649183732284054
      - 0.32649183732284054
      - 0.32649183732284054
      - 0.32649183732284054
      - 0.32649183732284054
      - 0.32649183732284054
      k1:
      - 963.7753498987772
      - 963.7753498987772
      - 963.7753498987772
      - 963.7753498987772
      - 963.7753498987772
      - 963.7753498987772
