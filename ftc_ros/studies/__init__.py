"""Studies: study files and seeded draws (study), the pool/Dask runner with its table, resume and plots
(runner), Optuna tuning (tuning).
"""
