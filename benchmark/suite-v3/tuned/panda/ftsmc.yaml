# Tuned by: ftc-ros tune --law ftsmc --robot panda --training benchmark/suite-v3/training/panda --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-ftsmc.db --out benchmark/suite-v3/tuned/panda/ftsmc.yaml
# Optuna study 'ftsmc-training-891c4c417669' in sqlite:///build/tuning/panda-ftsmc.db: best of 40 trials, trial 31, objective 5.892274e-07 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    ftsmc:
      u_s: 1.0846588823066874
      delta: 0.398593710074595
      c:
      - 0.9316054515533133
      - 0.9316054515533133
      - 0.9316054515533133
      - 0.9316054515533133
      - 0.9316054515533133
      - 0.9316054515533133
      - 0.9316054515533133
      d:
      - 0.01861839214667024
      - 0.01861839214667024
      - 0.01861839214667024
      - 0.01861839214667024
      - 0.01861839214667024
      - 0.01861839214667024
      - 0.01861839214667024
      lam:
      - 0.3315791094877738
      - 0.3315791094877738
      - 0.3315791094877738
      - 0.3315791094877738
      - 0.3315791094877738
      - 0.3315791094877738
      - 0.3315791094877738
      k1:
      - 1295.9447938806397
      - 1295.9447938806397
      - 1295.9447938806397
      - 1295.9447938806397
      - 1295.9447938806397
      - 1295.9447938806397
      - 1295.9447938806397
