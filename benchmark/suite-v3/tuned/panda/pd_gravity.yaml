# Tuned by: ftc-ros tune --law pd_gravity --robot panda --training benchmark/suite-v3/training/panda --seed 0 --search-low 0.001 --trials 40 --draws 2 --gains-only --storage sqlite:///build/tuning/panda-pd_gravity.db --out benchmark/suite-v3/tuned/panda/pd_gravity.yaml
# Optuna study 'pd_gravity-training-80ebc8ce1002' in sqlite:///build/tuning/panda-pd_gravity.db: best of 40 trials, trial 34, objective 1.249244e-06 (mean MSE sum over 6 scenario(s), rad^2)
# Sampler: TPE seeded 0; budget: 40 trials this run, 40 in the study
# At a search bound: none
/**:
  ros__parameters:
    pd_gravity:
      kp:
      - 6350.455173882327
      - 6350.455173882327
      - 6350.455173882327
      - 6350.455173882327
      - 6350.455173882327
      - 6350.455173882327
      - 6350.455173882327
      kd:
      - 4.059177056586002
      - 4.059177056586002
      - 4.059177056586002
      - 4.059177056586002
      - 4.059177056586002
      - 4.059177056586002
      - 4.059177056586002
