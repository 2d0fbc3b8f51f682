# Tuned by: ftc-ros tune --law pftc_stsmc_bl --robot panda --training benchmark/suite-v3/training/panda --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-pftc_stsmc_bl.db --out benchmark/suite-v3/tuned/panda/pftc_stsmc_bl.yaml
# Optuna study 'pftc_stsmc_bl-training-9db4e2fe96a5' in sqlite:///build/tuning/panda-pftc_stsmc_bl.db: best of 40 trials, trial 30, objective 2.692689e-05 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
# Search centred on pftc_stsmc's gains for this robot (pftc_stsmc_bl has none of its own for 7 joints; its own fields at their defaults)
/**:
  ros__parameters:
    pftc_stsmc_bl:
      u_s: 0.3571656957842911
      delta: 0.021636979797543386
      psi:
      - 206.27100816168775
      - 206.27100816168775
      - 206.27100816168775
      - 206.27100816168775
      - 206.27100816168775
      - 206.27100816168775
      - 206.27100816168775
      alpha:
      - 0.0999173368714456
      - 0.0999173368714456
      - 0.0999173368714456
      - 0.0999173368714456
      - 0.0999173368714456
      - 0.0999173368714456
      - 0.0999173368714456
      beta:
      - 0.5879158410980909
      - 0.5879158410980909
      - 0.5879158410980909
      - 0.5879158410980909
      - 0.5879158410980909
      - 0.5879158410980909
      - 0.5879158410980909
      lam:
      - 0.5724575662243739
      - 0.5724575662243739
      - 0.5724575662243739
      - 0.5724575662243739
      - 0.5724575662243739
      - 0.5724575662243739
      - 0.5724575662243739
      k:
      - 89.55690799739789
      - 89.55690799739789
      - 89.55690799739789
      - 89.55690799739789
      - 89.55690799739789
      - 89.55690799739789
      - 89.55690799739789
      gamma: 0.6017909550636676
      a0: 0.04902574463114685
      a1: 0.191223490331718
      a2: 0.01070370157939322
      phi: 0.1353756530749046
