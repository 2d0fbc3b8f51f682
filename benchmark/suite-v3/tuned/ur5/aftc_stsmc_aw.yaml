# Tuned by: ftc-ros tune --law aftc_stsmc_aw --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-aftc_stsmc_aw.db --out benchmark/suite-v3/tuned/ur5/aftc_stsmc_aw.yaml
# Optuna study 'aftc_stsmc_aw-training-e1f0d100c79a' in sqlite:///build/tuning/ur5-aftc_stsmc_aw.db: best of 40 trials, trial 32, objective 4.825933e-09 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: aftc_stsmc_aw.beta (low), aftc_stsmc_aw.eso_a3 (high)
/**:
  ros__parameters:
    aftc_stsmc_aw:
      u_s: 0.14673249905978514
      delta: 1.710418109570546
      psi:
      - 3.2281021192340327
      - 3.2281021192340327
      - 3.2281021192340327
      - 3.2281021192340327
      - 3.2281021192340327
      - 3.2281021192340327
      alpha:
      - 3.6672381671289083
      - 3.6672381671289083
      - 3.6672381671289083
      - 3.6672381671289083
      - 3.6672381671289083
      - 3.6672381671289083
      beta:
      - 0.053122512715536176
      - 0.053122512715536176
      - 0.053122512715536176
      - 0.053122512715536176
      - 0.053122512715536176
      - 0.053122512715536176
      lam:
      - 0.7097837605414522
      - 0.7097837605414522
      - 0.7097837605414522
      - 0.7097837605414522
      - 0.7097837605414522
      - 0.7097837605414522
      gamma:
      - 13.711857571110809
      - 13.711857571110809
      - 13.711857571110809
      - 13.711857571110809
      - 13.711857571110809
      - 13.711857571110809
      k1:
      - 101.83893606569568
      - 101.83893606569568
      - 101.83893606569568
      - 101.83893606569568
      - 101.83893606569568
      - 101.83893606569568
      eso_a1: 2.0000416546285114
      eso_a2: 8.850879567673097
      eso_a3: 9.275789583032319
      eso_eps: 0.016224272883625403
