# Tuned by: ftc-ros tune --law ndob_ct --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-ndob_ct.db --out benchmark/suite-v3/tuned/ur5/ndob_ct.yaml
# Optuna study 'ndob_ct-training-fe5e76148a0d' in sqlite:///build/tuning/ur5-ndob_ct.db: best of 40 trials, trial 36, objective 2.774578e-09 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    ndob_ct:
      kp:
      - 19884.578595000137
      - 19884.578595000137
      - 19884.578595000137
      - 19884.578595000137
      - 19884.578595000137
      - 19884.578595000137
      kd:
      - 177.2993434171203
      - 177.2993434171203
      - 177.2993434171203
      - 177.2993434171203
      - 177.2993434171203
      - 177.2993434171203
      c: 1100.7401483745734
