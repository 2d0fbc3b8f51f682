# Tuned by: ftc-ros tune --law nn_stsmc --robot panda --training benchmark/suite-v3/training/panda --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-nn_stsmc.db --out benchmark/suite-v3/tuned/panda/nn_stsmc.yaml
# Optuna study 'nn_stsmc-training-70a84f932094' in sqlite:///build/tuning/panda-nn_stsmc.db: best of 40 trials, trial 26, objective 7.336896e-08 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    nn_stsmc:
      u_s: 0.6179633141426311
      delta: 0.40211141363489894
      psi:
      - 4.755825341037568
      - 4.755825341037568
      - 4.755825341037568
      - 4.755825341037568
      - 4.755825341037568
      - 4.755825341037568
      - 4.755825341037568
      alpha:
      - 1.0815390447666138
      - 1.0815390447666138
      - 1.0815390447666138
      - 1.0815390447666138
      - 1.0815390447666138
      - 1.0815390447666138
      - 1.0815390447666138
      beta:
      - 0.09480436547856742
      - 0.09480436547856742
      - 0.09480436547856742
      - 0.09480436547856742
      - 0.09480436547856742
      - 0.09480436547856742
      - 0.09480436547856742
      lam:
      - 0.4784758696589061
      - 0.4784758696589061
      - 0.4784758696589061
      - 0.4784758696589061
      - 0.4784758696589061
      - 0.4784758696589061
      - 0.4784758696589061
      k:
      - 197.5699969929384
      - 197.5699969929384
      - 197.5699969929384
      - 197.5699969929384
      - 197.5699969929384
      - 197.5699969929384
      - 197.5699969929384
      eta: 1.4012103233861657
      bound_eps: 1.3025328787492176
      bound_eps_dot: 5.140945883917911
