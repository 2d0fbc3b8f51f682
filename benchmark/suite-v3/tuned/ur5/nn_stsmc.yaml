# Tuned by: ftc-ros tune --law nn_stsmc --robot ur5 --training benchmark/suite-v3/training/ur5 --seed 0 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/ur5-nn_stsmc.db --out benchmark/suite-v3/tuned/ur5/nn_stsmc.yaml
# Optuna study 'nn_stsmc-training-e0425cbe3355' in sqlite:///build/tuning/ur5-nn_stsmc.db: best of 40 trials, trial 37, objective 5.416729e-08 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    nn_stsmc:
      u_s: 0.12903485401443096
      delta: 0.9392291058402649
      psi:
      - 2.934479206457901
      - 2.934479206457901
      - 2.934479206457901
      - 2.934479206457901
      - 2.934479206457901
      - 2.934479206457901
      alpha:
      - 3.36087292030667
      - 3.36087292030667
      - 3.36087292030667
      - 3.36087292030667
      - 3.36087292030667
      - 3.36087292030667
      beta:
      - 0.08473007203227732
      - 0.08473007203227732
      - 0.08473007203227732
      - 0.08473007203227732
      - 0.08473007203227732
      - 0.08473007203227732
      lam:
      - 0.5011600781657644
      - 0.5011600781657644
      - 0.5011600781657644
      - 0.5011600781657644
      - 0.5011600781657644
      - 0.5011600781657644
      k:
      - 235.25938130558382
      - 235.25938130558382
      - 235.25938130558382
      - 235.25938130558382
      - 235.25938130558382
      - 235.25938130558382
      eta: 0.23692436936141048
      bound_eps: 0.6146249672663908
      bound_eps_dot: 4.787194615766126
