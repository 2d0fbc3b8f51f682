"""Numbers printed in the paper, for comparison only (never targets)."""

#: Table 2, MSE per joint (rad^2), by our law name.
TABLE2 = {
    "ftsmc": {"joint1": 1.7027e-8, "joint2": 1.5918e-6, "joint3": 2.1176e-6},
    "aftc_stsmc": {"joint1": 6.0705e-11, "joint2": 3.9397e-9, "joint3": 5.9448e-9},
    "pftc_stsmc": {"joint1": 8.4325e-9, "joint2": 1.7215e-8, "joint3": 1.0103e-8},
    "nn_stsmc": {"joint1": 8.4292e-10, "joint2": 2.2357e-9, "joint3": 3.4783e-9},
}
