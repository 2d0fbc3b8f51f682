# Tuned by: ftc-ros tune --law computed_torque --robot panda --training benchmark/suite-v3/training/panda --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-computed_torque.db --out benchmark/suite-v3/tuned/panda/computed_torque.yaml
# Optuna study 'computed_torque-training-f0f261a5bfe8' in sqlite:///build/tuning/panda-computed_torque.db: best of 40 trials, trial 39, objective 2.814842e-06 (mean MSE sum over 6 scenario(s), rad^2)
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
      - 35275.658586705336
      kd:
      - 91.53401810167486
      - 91.53401810167486
      - 91.53401810167486
      - 91.53401810167486
      - 91.53401810167486
      - 91.53401810167486
      - 91.53401810167486
