# Tuned by: ftc-ros tune --law aftc_stsmc_aw --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-aftc_stsmc_aw.db --out benchmark/suite-v3/tuned/tx60l/aftc_stsmc_aw.yaml
# Optuna study 'aftc_stsmc_aw-training-426830aaaa97' in sqlite:///build/tuning/tx60l-aftc_stsmc_aw.db: best of 40 trials, trial 19, objective 8.021187e-05 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: aftc_stsmc_aw.eso_eps (low)
/**:
  ros__parameters:
    aftc_stsmc_aw:
      u_s: 0.740490335257268
      delta: 2.1254192155110396
      psi:
      - 1.4391555075932598
      - 1.4391555075932598
      - 1.4391555075932598
      alpha:
      - 0.5118140793584235
      - 0.5118140793584235
      - 0.5118140793584235
      beta:
      - 1.1495661822702667
      - 1.1495661822702667
      - 1.1495661822702667
      lam:
      - 0.8657222990080676
      - 0.8657222990080676
      - 0.8657222990080676
      gamma:
      - 2.4537561409170685
      - 2.4537561409170685
      - 2.4537561409170685
      k1:
      - 434.3961880110563
      - 434.3961880110563
      - 597.2947585152024
      eso_a1: 2.4611805672966116
      eso_a2: 1.696224392376103
      eso_a3: 0.6317128370904739
      eso_eps: 0.017347938721471744
