"""Results: Table 2 metrics, ensembles, the paper's numbers and when a run compares with them, tables,
the report, Figures 3-5 and provenance.
"""
