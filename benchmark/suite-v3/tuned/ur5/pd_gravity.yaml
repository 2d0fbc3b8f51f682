# Tuned by: ftc-ros tune --law pd_gravity --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-pd_gravity.db --out benchmark/suite-v3/tuned/ur5/pd_gravity.yaml
# Optuna study 'pd_gravity-training-b5a256da94f0' in sqlite:///build/tuning/ur5-pd_gravity.db: best of 40 trials, trial 14, objective 2.416570e-07 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    pd_gravity:
      kp:
      - 21225.702111568
      - 21225.702111568
      - 21225.702111568
      - 21225.702111568
      - 21225.702111568
      - 21225.702111568
      kd:
      - 24.31750097114878
      - 24.31750097114878
      - 24.31750097114878
      - 24.31750097114878
      - 24.31750097114878
      - 24.31750097114878
