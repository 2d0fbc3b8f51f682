# Tuned by: ftc-ros tune --law pftc_stsmc --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-pftc_stsmc.db --out benchmark/suite-v3/tuned/ur5/pftc_stsmc.yaml
# Optuna study 'pftc_stsmc-training-3d7caa2645c3' in sqlite:///build/tuning/ur5-pftc_stsmc.db: best of 40 trials, trial 33, objective 1.949746e-05 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    pftc_stsmc:
      u_s: 0.1994636359394316
      delta: 0.12007898569320169
      psi:
      - 32.425470766988546
      - 32.425470766988546
      - 32.425470766988546
      - 32.425470766988546
      - 32.425470766988546
      - 32.425470766988546
      alpha:
      - 0.34557637166872385
      - 0.34557637166872385
      - 0.34557637166872385
      - 0.34557637166872385
      - 0.34557637166872385
      - 0.34557637166872385
      beta:
      - 3.84894196883379
      - 3.84894196883379
      - 3.84894196883379
      - 3.84894196883379
      - 3.84894196883379
      - 3.84894196883379
      lam:
      - 0.17742072560105085
      - 0.17742072560105085
      - 0.17742072560105085
      - 0.17742072560105085
      - 0.17742072560105085
      - 0.17742072560105085
      k:
      - 1126.2014390486065
      - 1126.2014390486065
      - 1126.2014390486065
      - 1126.2014390486065
      - 1126.2014390486065
      - 1126.2014390486065
      gamma: 0.05250578940462042
      a0: 2.575283917449111
      a1: 0.34320402344428036
      a2: 0.6159460436139346
