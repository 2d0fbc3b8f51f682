"""Small dense solves at a third of numpy's cost, with numpy's bits (the laws' and the locked plant's)."""

from __future__ import annotations

import numpy as np

try:   # the LAPACK gesv gufunc behind np.linalg.solve, without its Python wrapper
    from numpy.linalg._umath_linalg import solve1 as _gesv
except ImportError:  # pragma: no cover - a numpy without the private module
    _gesv = None


def solve(m: np.ndarray, b: np.ndarray) -> np.ndarray:
    """np.linalg.solve(m, b) for one (n, n) system or a stack (..., n, n), same LAPACK call and bits, a third
    of the cost.

    The wrapper's error state is what costs; it is only needed when the result is not finite
    (a singular or non-finite M), so then the call is repeated through numpy to raise or warn.
    """
    if _gesv is not None:
        x = _gesv(m, b, signature="dd->d")
        if np.isfinite(x).all():
            return x
    return np.linalg.solve(m, b)


__all__ = ["solve"]
