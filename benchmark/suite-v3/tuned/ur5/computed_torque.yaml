# Tuned by: ftc-ros tune --law computed_torque --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-computed_torque.db --out benchmark/suite-v3/tuned/ur5/computed_torque.yaml
# Optuna study 'computed_torque-training-e8b840cdedd1' in sqlite:///build/tuning/ur5-computed_torque.db: best of 40 trials, trial 39, objective 1.045342e-06 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: computed_torque.kp (high), computed_torque.kd (high)
/**:
  ros__parameters:
    computed_torque:
      kp:
      - 35275.658586705336
      - 35275.658586705336
      - 35275.658586705336
      - 35275.658586705336
      - 35275.658586705336
      - 35275.658586705336
      kd:
      - 91.53401810167486
      - 91.53401810167486
      - 91.53401810167486
      - 91.53401810167486
      - 91.53401810167486
      - 91.53401810167486
