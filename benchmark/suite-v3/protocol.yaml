# suite-v3's frozen protocol: what every result of this suite depends on. A run id digests this file's
# content (with the scenario's file, the draw and the law's full effective gains), so a change here is
# a new protocol whose rows never mix with these. Read by ftc_ros/studies/protocol.py.
suite: suite-v3
version: 3
description: >-
  The FTC benchmark's third suite: the paper's arm and two others, Eq. 55's fault and the classes the
  field expects (free-swinging, locked and intermittent joints, encoder faults, feasible saturation,
  an actuator and a sensor fault together, a velocity differentiated from quantised encoder positions).
plant:                        # set on every scenario: a scenario file may not change these
  engine: pinocchio           # Pinocchio's ABA, the reference
  control_period: 0.001       # s: 1 kHz (the paper states no sample period: our choice, docs/reproduction.md)
  integration_step: 0.0001    # s: RK4, 10 steps per period
  duration: 10.0              # s of sim time per run
robots:                       # the URDFs the results are for (sha256), and the real actuators' limits (Nm)
  tx60l: {urdf_sha256: 6810abc0361b22f2fe17ce6267e7956060feae8d91d8979af043ab4ddb6c4862,
          effort_limits: [126.0, 47.0, 32.0]}   # the real TX60L's (config/paper_tx60l_limits.yaml)
  ur5: {urdf_sha256: cede880fc2a987ef9dd23bbcda3e0ad1e7b1df8b58d638d100cfbff8ebc806cb, effort_limits: urdf}
  panda: {urdf_sha256: 63792d2679f22c4e41cda2c4d9d903644e628970ad0656b9eec8485113941555, effort_limits: urdf}
failure:                      # a run fails (task level) on any of: the safety brake, a non-finite state, or
  error_norm_rad: 0.1         # the tracking error's 2-norm over the scored joints above this
  for_s: 0.5                  # for longer than this, continuously
scoring:                      # absolute per law (ftc_ros/studies/score.py): per draw log10(law / reference)
  reference_law: computed_torque   # the textbook model-based baseline (the paper's own FTSMC fails in its scenario here: docs/benchmark.md)
  cap: 2.0                    # clipped to [-2, 2]; a failure counts +2, the reference's failure -2
  metrics:                    # weights of the scenario score (lower is better on each)
    mse: 1.0
    peak_after: 0.5
    rms_torque: 0.25
    tv_per_s: 0.25
statistics:
  alpha: 0.05                 # Holm-corrected Wilcoxon per scenario, Friedman + Nemenyi overall
  bootstrap: 2000
draws: 30                     # per law and scenario (docs/benchmark.md says the n reached)
