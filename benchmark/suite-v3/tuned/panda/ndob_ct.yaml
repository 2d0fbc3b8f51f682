# Tuned by: ftc-ros tune --law ndob_ct --robot panda --training benchmark/suite-v3/training/panda --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-ndob_ct.db --out benchmark/suite-v3/tuned/panda/ndob_ct.yaml
# Optuna study 'ndob_ct-training-a424b014d55a' in sqlite:///build/tuning/panda-ndob_ct.db: best of 40 trials, trial 25, objective 4.160302e-09 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: ndob_ct.kp (high)
/**:
  ros__parameters:
    ndob_ct:
      kp:
      - 25892.209046131255
      - 25892.209046131255
      - 25892.209046131255
      - 25892.209046131255
      - 25892.209046131255
      - 25892.209046131255
      - 25892.209046131255
      kd:
      - 176.16414875784008
      - 176.16414875784008
      - 176.16414875784008
      - 176.16414875784008
      - 176.16414875784008
      - 176.16414875784008
      - 176.16414875784008
      c: 824.5341347683191
