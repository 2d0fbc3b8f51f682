# Tuned by: ftc-ros tune --law nn_stsmc --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-nn_stsmc.db --out benchmark/suite-v3/tuned/tx60l/nn_stsmc.yaml
# Optuna study 'nn_stsmc-training-6ad2658716a1' in sqlite:///build/tuning/tx60l-nn_stsmc.db: best of 40 trials, trial 29, objective 2.000000e+02 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    nn_stsmc:
      u_s: 0.08977249509643118
      delta: 0.1552558958503927
      psi:
      - 0.28723765121324196
      - 0.28723765121324196
      - 0.28723765121324196
      alpha:
      - 1.0965956389288785
      - 1.0965956389288785
      - 1.0965956389288785
      beta:
      - 5.022280458987863
      - 5.022280458987863
      - 5.022280458987863
      lam:
      - 0.33879192430320626
      - 0.33879192430320626
      - 0.33879192430320626
      k:
      - 344.97346250868725
      - 344.97346250868725
      - 474.3385109494449
      eta: 0.0012427841501140456
      bound_eps: 0.11780404047102076
      bound_eps_dot: 2.171360752013484
