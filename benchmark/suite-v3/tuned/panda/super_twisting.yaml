# Tuned by: ftc-ros tune --law super_twisting --robot panda --training benchmark/suite-v3/training/panda --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-super_twisting.db --out benchmark/suite-v3/tuned/panda/super_twisting.yaml
# Optuna study 'super_twisting-training-c5dedd06e3fe' in sqlite:///build/tuning/panda-super_twisting.db: best of 40 trials, trial 35, objective 4.322288e-09 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    super_twisting:
      c:
      - 170.66391891448865
      - 170.66391891448865
      - 170.66391891448865
      - 170.66391891448865
      - 170.66391891448865
      - 170.66391891448865
      - 170.66391891448865
      k1:
      - 83.6104291884551
      - 83.6104291884551
      - 83.6104291884551
      - 83.6104291884551
      - 83.6104291884551
      - 83.6104291884551
      - 83.6104291884551
      k2:
      - 1130.0372425676446
      - 1130.0372425676446
      - 1130.0372425676446
      - 1130.0372425676446
      - 1130.0372425676446
      - 1130.0372425676446
      - 1130.0372425676446
