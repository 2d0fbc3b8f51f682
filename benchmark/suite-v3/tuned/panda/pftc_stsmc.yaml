# Tuned by: ftc-ros tune --law pftc_stsmc --robot panda --training benchmark/suite-v3/training/panda --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-pftc_stsmc.db --out benchmark/suite-v3/tuned/panda/pftc_stsmc.yaml
# Optuna study 'pftc_stsmc-training-ceb37ceb7ff6' in sqlite:///build/tuning/panda-pftc_stsmc.db: best of 40 trials, trial 16, objective 6.165376e-07 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    pftc_stsmc:
      u_s: 0.17773003875243362
      delta: 0.5466006932799269
      psi:
      - 42.25102863659543
      - 42.25102863659543
      - 42.25102863659543
      - 42.25102863659543
      - 42.25102863659543
      - 42.25102863659543
      - 42.25102863659543
      alpha:
      - 0.21902171006128807
      - 0.21902171006128807
      - 0.21902171006128807
      - 0.21902171006128807
      - 0.21902171006128807
      - 0.21902171006128807
      - 0.21902171006128807
      beta:
      - 0.047684888933993225
      - 0.047684888933993225
      - 0.047684888933993225
      - 0.047684888933993225
      - 0.047684888933993225
      - 0.047684888933993225
      - 0.047684888933993225
      lam:
      - 0.8006317130272195
      - 0.8006317130272195
      - 0.8006317130272195
      - 0.8006317130272195
      - 0.8006317130272195
      - 0.8006317130272195
      - 0.8006317130272195
      k:
      - 172.3907293695499
      - 172.3907293695499
      - 172.3907293695499
      - 172.3907293695499
      - 172.3907293695499
      - 172.3907293695499
      - 172.3907293695499
      gamma: 0.17704597503268904
      a0: 0.6062965831648511
      a1: 0.0176984139935676
      a2: 0.08839862440938567
