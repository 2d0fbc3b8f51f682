# Tuned by: ftc-ros tune --law pftc_stsmc --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-pftc_stsmc.db --out benchmark/suite-v3/tuned/tx60l/pftc_stsmc.yaml
# Optuna study 'pftc_stsmc-training-c144452b110f' in sqlite:///build/tuning/tx60l-pftc_stsmc.db: best of 40 trials, trial 35, objective 5.465482e-05 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    pftc_stsmc:
      u_s: 0.6846085338707907
      delta: 0.14204687115393816
      psi:
      - 6.462889938136249
      - 6.462889938136249
      - 6.462889938136249
      alpha:
      - 0.33709642312686594
      - 0.33709642312686594
      - 0.33709642312686594
      beta:
      - 3.8301156930916886
      - 3.8301156930916886
      - 3.8301156930916886
      lam:
      - 0.10259153379150679
      - 0.10259153379150679
      - 0.10259153379150679
      k:
      - 494.12611012974344
      - 494.12611012974344
      - 679.4234014283973
      gamma: 0.17135619975559482
      a0: 27.880823252849535
      a1: 9.441415426090401
      a2: 16.722929715573137
