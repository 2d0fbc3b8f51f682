# Tuned by: ftc-ros tune --law pftc_stsmc_bl --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-pftc_stsmc_bl.db --out benchmark/suite-v3/tuned/tx60l/pftc_stsmc_bl.yaml
# Optuna study 'pftc_stsmc_bl-training-598ef4a38cbb' in sqlite:///build/tuning/tx60l-pftc_stsmc_bl.db: best of 40 trials, trial 32, objective 1.555156e-05 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: pftc_stsmc_bl.a0 (high), pftc_stsmc_bl.a2 (low)
/**:
  ros__parameters:
    pftc_stsmc_bl:
      u_s: 0.7454169000129303
      delta: 2.0598390854779476
      psi:
      - 17.950501879719123
      - 17.950501879719123
      - 17.950501879719123
      alpha:
      - 0.8265523058084993
      - 0.8265523058084993
      - 0.8265523058084993
      beta:
      - 0.4279312061654404
      - 0.4279312061654404
      - 0.4279312061654404
      lam:
      - 0.7722468042853157
      - 0.7722468042853157
      - 0.7722468042853157
      k:
      - 50.19104290170673
      - 50.19104290170673
      - 69.01268398984675
      gamma: 0.0570012012823878
      a0: 49.49393851026116
      a1: 83.78502670234226
      a2: 0.523788965204685
      phi: 0.09684142048345008
