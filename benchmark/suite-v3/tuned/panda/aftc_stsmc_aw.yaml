# Tuned by: ftc-ros tune --law aftc_stsmc_aw --robot panda --training benchmark/suite-v3/training/panda --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-aftc_stsmc_aw.db --out benchmark/suite-v3/tuned/panda/aftc_stsmc_aw.yaml
# Optuna study 'aftc_stsmc_aw-training-eb0fcda68557' in sqlite:///build/tuning/panda-aftc_stsmc_aw.db: best of 40 trials, trial 25, objective 7.607590e-09 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    aftc_stsmc_aw:
      u_s: 0.10697098658984475
      delta: 1.9108965447859483
      psi:
      - 7.828273404957561
      - 7.828273404957561
      - 7.828273404957561
      - 7.828273404957561
      - 7.828273404957561
      - 7.828273404957561
      - 7.828273404957561
      alpha:
      - 0.6736442832902236
      - 0.6736442832902236
      - 0.6736442832902236
      - 0.6736442832902236
      - 0.6736442832902236
      - 0.6736442832902236
      - 0.6736442832902236
      beta:
      - 0.5315680678987135
      - 0.5315680678987135
      - 0.5315680678987135
      - 0.5315680678987135
      - 0.5315680678987135
      - 0.5315680678987135
      - 0.5315680678987135
      lam:
      - 0.8631501764423601
      - 0.8631501764423601
      - 0.8631501764423601
      - 0.8631501764423601
      - 0.8631501764423601
      - 0.8631501764423601
      - 0.8631501764423601
      gamma:
      - 16.50395988167795
      - 16.50395988167795
      - 16.50395988167795
      - 16.50395988167795
      - 16.50395988167795
      - 16.50395988167795
      - 16.50395988167795
      k1:
      - 345.5705712173808
      - 345.5705712173808
      - 345.5705712173808
      - 345.5705712173808
      - 345.5705712173808
      - 345.5705712173808
      - 345.5705712173808
      eso_a1: 14.160733133857917
      eso_a2: 13.302436338282266
      eso_a3: 5.873720951216442
      eso_eps: 0.023239870377616257
