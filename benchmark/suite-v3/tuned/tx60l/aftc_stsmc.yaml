# Tuned by: ftc-ros tune --law aftc_stsmc --training benchmark/suite-v3/training --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/tx60l-aftc_stsmc.db --out benchmark/suite-v3/tuned/tx60l/aftc_stsmc.yaml
# Optuna study 'aftc_stsmc-training-b73a8b5b988e' in sqlite:///build/tuning/tx60l-aftc_stsmc.db: best of 40 trials, trial 28, objective 1.365532e-05 (mean MSE sum over 10 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    aftc_stsmc:
      u_s: 0.06781729944875596
      delta: 1.5101330394653396
      psi:
      - 4.177513318367299
      - 4.177513318367299
      - 4.177513318367299
      alpha:
      - 0.2525081215576923
      - 0.2525081215576923
      - 0.2525081215576923
      beta:
      - 0.951059254344662
      - 0.951059254344662
      - 0.951059254344662
      lam:
      - 0.8674092298281436
      - 0.8674092298281436
      - 0.8674092298281436
      gamma:
      - 2.5820678504617676
      - 2.5820678504617676
      - 2.5820678504617676
      k1:
      - 268.7003190940627
      - 268.7003190940627
      - 369.46293875433616
      eso_a1: 4.251041717758393
      eso_a2: 21.627546271347477
      eso_a3: 3.2173188962242905
      eso_eps: 0.01972825829149562
