"""Synchronization error of paper Section 3.1: epsilon = T e (Eq. 11-12).

Following errata.md, T is read from Eq. 11 with cyclic neighbours (Eq. 13's printed layout
contradicts Eq. 11): row i has 1 + psi_i psi_{i-1} on the diagonal and -psi_i at columns
i-1 and i+1 (indices mod n). For n = 3 and psi = 2 this is T = 7 I - 2 * ones((3, 3)).
"""

from __future__ import annotations

import numpy as np


def sync_matrix(psi: np.ndarray) -> np.ndarray:
    """T of Eq. 12 for coupling gains psi, shape (n,) -> (n, n). Needs n >= 2."""
    psi = np.asarray(psi, dtype=float)
    n = psi.size
    if n < 2:
        raise ValueError("the synchronization error couples joints: it needs n >= 2")
    t = np.zeros((n, n))
    for i in range(n):
        t[i, i] += 1.0 + psi[i] * psi[i - 1]
        t[i, (i - 1) % n] -= psi[i]
        t[i, (i + 1) % n] -= psi[i]
    return t
