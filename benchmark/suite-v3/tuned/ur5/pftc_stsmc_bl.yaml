# Tuned by: ftc-ros tune --law pftc_stsmc_bl --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-pftc_stsmc_bl.db --out benchmark/suite-v3/tuned/ur5/pftc_stsmc_bl.yaml
# Optuna study 'pftc_stsmc_bl-training-754fd3d6ee22' in sqlite:///build/tuning/ur5-pftc_stsmc_bl.db: best of 40 trials, trial 23, objective 2.096451e-05 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: pftc_stsmc_bl.a0 (high)
# Search centred on pftc_stsmc's gains for this robot (pftc_stsmc_bl has none of its own for 6 joints; its own fields at their defaults)
/**:
  ros__parameters:
    pftc_stsmc_bl:
      u_s: 0.23161121043416708
      delta: 0.08658542551930436
      psi:
      - 37.76353367843535
      - 37.76353367843535
      - 37.76353367843535
      - 37.76353367843535
      - 37.76353367843535
      - 37.76353367843535
      alpha:
      - 0.6685015937836984
      - 0.6685015937836984
      - 0.6685015937836984
      - 0.6685015937836984
      - 0.6685015937836984
      - 0.6685015937836984
      beta:
      - 0.6845168035433739
      - 0.6845168035433739
      - 0.6845168035433739
      - 0.6845168035433739
      - 0.6845168035433739
      - 0.6845168035433739
      lam:
      - 0.21628911922246638
      - 0.21628911922246638
      - 0.21628911922246638
      - 0.21628911922246638
      - 0.21628911922246638
      - 0.21628911922246638
      k:
      - 81.15685585309882
      - 81.15685585309882
      - 81.15685585309882
      - 81.15685585309882
      - 81.15685585309882
      - 81.15685585309882
      gamma: 0.052300493914989116
      a0: 52.20804921558746
      a1: 2.5067520668078136
      a2: 0.9819162895751818
      phi: 0.28593156973863054
