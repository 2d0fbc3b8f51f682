"""A run as a record (:class:`RunSeries`: what a simulated run and a run read from a bag both offer) and
its tracking metrics: the paper's Table 2 MSE, and the peaking after the fault onset.

Arrays: t shape (N,), e shape (N, n) with e = q_d - q sampled every control period.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType

import numpy as np

from ..params.paper import paper_differences

PEAK_WINDOW_S = 0.5


def mse(e: np.ndarray) -> np.ndarray:
    """Table 2: mean over all samples of e_i^2, per joint, shape (n,)."""
    return np.mean(np.square(e), axis=0)


def _max_abs(e: np.ndarray, mask: np.ndarray, n: int) -> np.ndarray:
    return np.max(np.abs(e[mask]), axis=0) if np.any(mask) else np.full(n, np.nan)


def tracking_metrics(t: np.ndarray, e: np.ndarray, onset: float | None, joint_names: list[str]) -> dict:
    """MSE, max |e| before/after the onset and the peak |e| in the 0.5 s after it, by joint name."""
    n = e.shape[1]
    out = {"mse": dict(zip(joint_names, mse(e).tolist()))}
    if onset is not None:
        before, after = t < onset, t >= onset
        peak = (t >= onset) & (t <= onset + PEAK_WINDOW_S)
        out["max_abs_error_before_fault"] = dict(zip(joint_names, _max_abs(e, before, n).tolist()))
        out["max_abs_error_after_fault"] = dict(zip(joint_names, _max_abs(e, after, n).tolist()))
        out["peak_abs_error_after_onset"] = dict(zip(joint_names, _max_abs(e, peak, n).tolist()))
        out["error_correlation_before_fault"] = error_correlation(e[before])
        out["error_correlation_after_fault"] = error_correlation(e[after])
    else:
        out["max_abs_error"] = dict(zip(joint_names, np.max(np.abs(e), axis=0).tolist()))
        out["error_correlation"] = error_correlation(e)
    return out


class RunSeries:
    """What a run's time series offers, from ``t``, ``q``, ``q_ref``, ``tau_delivered``, ``joint_names``,
    ``law``, ``fault_onset``, ``events``, ``params`` and ``detections``: the names both a simulated run
    (:class:`~ftc_ros.run.simulator.SimResult`) and a run read from a bag (:class:`~ftc_ros.bag.reader.BagRun`)
    give the same quantities."""

    events: Sequence[dict] = ()
    params: Mapping = MappingProxyType({})
    detections: Sequence[dict] = ()

    @property
    def e(self) -> np.ndarray:
        """e = q_d - q, shape (N, n)."""
        return self.q_ref - self.q

    @property
    def samples(self) -> int:
        """Number of samples in the run."""
        return self.t.size

    def metrics(self) -> dict:
        """Table 2's metrics of the run: MSE per joint, max errors before and after the fault, peak error."""
        return tracking_metrics(self.t, self.e, self.fault_onset, self.joint_names)

    @property
    def law_switches(self) -> list[dict]:
        """The run's changes of ``control_law`` (``{"t", "value", ...}``), in time order."""
        return [e for e in self.events if e["name"] == "control_law"]

    @property
    def title(self) -> str:
        """What actually ran: ``nn_stsmc``, or ``nn_stsmc -> aftc_stsmc at 12.3 s``."""
        return " -> ".join([self.law] + [f"{e['value']} at {e['t']:.1f} s" for e in self.law_switches])

    def summary(self, source: str) -> dict:
        """One run in the contract's JSON shape, plus the metrics, what changed while it ran, and
        whether it is the paper's scenario (only then is it compared with the printed Table 2)."""
        duration = float(self.t[-1] - self.t[0])
        events = list(self.events)
        differences = paper_differences(self.law, self.params or {}, duration, events)
        return {"control_law": self.law, "title": self.title, "source": source, "duration_s": duration,
                "samples": self.samples, **self.metrics(), "events": events,
                "detections": [{k: d[k] for k in ("joint", "t", "source")} for d in self.detections],
                "comparable_to_paper": not differences, "paper_differences": differences}


def error_correlation(e: np.ndarray) -> float:
    """Mean pairwise correlation of the joints' errors (Figure 4's "errors become similar").

    1: the joints' errors move together (synchronized); 0: unrelated; < 0: opposed.
    """
    if e.shape[0] < 2 or e.shape[1] < 2:
        return float("nan")
    c = np.corrcoef(e.T)
    return float(np.mean(c[np.triu_indices_from(c, 1)]))
