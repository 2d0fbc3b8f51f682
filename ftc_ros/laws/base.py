"""What every control law shares: the law interface, gain handling, and the paper's
fractional-power, Remark 1 and Remark 2 helpers.

Notation (errata.md): e = q_d - q, e_dot = q_d_dot - q_dot, [x]^L = |x|^lambda sgn(x) elementwise.
"""

from __future__ import annotations

import dataclasses
import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from typing import Any, ClassVar

import numpy as np

from ..arm.model import RobotModel
from ..wire.messages import Reference

SAT_MODES = ("clip", "boundary_layer")


class GainError(ValueError):
    """A gain value that the law cannot use, with the reason."""


def sig_power(x: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """[x]^Lambda = |x|^lambda sgn(x), elementwise (Definition 1)."""
    return np.abs(x) ** lam * np.sign(x)


def power_rate(x: np.ndarray, x_dot: np.ndarray, lam: np.ndarray, limit: float, floor: float = 0.0) -> np.ndarray:
    """Remark 1 (Eq. 53, symmetric): clip(lambda |x|^(lambda-1) x_dot, -u_s, u_s).

    This is d/dt [x]^Lambda (Definition 3), singular at x = 0 for lambda < 1; there the clip
    takes the sign of x_dot (0 when x_dot = 0 too). ``floor`` > 0 (not in the paper) evaluates
    |x| no smaller than it, which bounds the gain lambda |x|^(lambda-1) by lambda floor^(lambda-1).
    """
    ax = np.abs(x) if floor <= 0.0 else np.maximum(np.abs(x), floor)
    if ax.all():   # the usual case, without the cost of np.errstate (same arithmetic)
        return clip(lam * ax ** (lam - 1.0) * x_dot, limit)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = lam * ax ** (lam - 1.0) * x_dot
    u = np.where(np.isnan(u), 0.0, u)
    return clip(u, limit)


def matvec(m: np.ndarray, x: np.ndarray) -> np.ndarray:
    """m x for one (n, n) matrix and (n,) vector, or row by row for stacks (..., n, n) and (..., n).

    The same BLAS call per row as ``m @ x`` on one matrix (numpy's matmul loops gemv over the
    stack), so a row of a batched run has the bits of the single run (a test pins it).
    """
    if x.ndim == 1 and m.ndim == 2:   # one run: the plain product, the same gemv and bits, less overhead
        return m @ x
    return np.matmul(m, x[..., None])[..., 0]


def dot(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """x . y over the last axis, shape (...,); the bits of ``x @ y`` for one pair of vectors."""
    if x.ndim == 1 and y.ndim == 1:
        return x @ y
    return np.matmul(x[..., None, :], y[..., :, None])[..., 0, 0]


def norm(x: np.ndarray) -> np.ndarray:
    """The Euclidean norm over the last axis, shape (...,); the bits of ``np.linalg.norm`` of one vector."""
    return np.sqrt(dot(x, x))


def clip(x: np.ndarray, limit: float) -> np.ndarray:
    """np.clip(x, -limit, limit) at a third of its cost on small arrays (NaN stays NaN)."""
    return np.minimum(np.maximum(x, -limit), limit)


def switching(s: np.ndarray, delta: float, mode: str = "clip") -> np.ndarray:
    """Remark 2 (Eq. 54), the smooth replacement of sign(S).

    ``clip`` (default, Eq. 54 literally): clip(s, -delta, delta).
    ``boundary_layer``: clip(s / delta, -1, 1).
    """
    if mode == "clip":
        return clip(s, delta)
    return clip(s / delta, 1.0)


def vector_field(default, *, rule: str = "positive", doc: str = "", tuned: bool = True):
    """A per-joint gain (shape (n,)); a length-1 default is broadcast to n joints. ``tuned=False``: a setting
    the law is told (the actuators' limits), which ``ftc-ros tune`` never searches."""
    return dataclasses.field(default=tuple(default), metadata={"vector": True, "rule": rule, "doc": doc,
                                                               "tuned": tuned})


def scalar_field(default, *, rule: str = "positive", doc: str = "", tuned: bool = True, scale: bool = False):
    """A scalar gain (``tuned`` as for :func:`vector_field`); ``scale``: a fraction that sets a time scale (an
    observer's epsilon), searched by ``tune`` on a log scale around its default, not uniformly in (0, 1)."""
    return dataclasses.field(default=default, metadata={"vector": False, "rule": rule, "doc": doc, "tuned": tuned,
                                                        "scale": scale})


def told_settings(gains_cls) -> set[str]:
    """The fields of a gains dataclass that are settings the law is told (``tuned=False``), not gains: the one
    rule ``ftc-ros tune`` and the benchmark's tuned entries both read."""
    return {f.name for f in dataclasses.fields(gains_cls) if not f.metadata.get("tuned", True)}


@dataclasses.dataclass(frozen=True)
class RemarkGains:
    """The saturations every law uses: Remark 1 (u_s) and Remark 2 (delta, its reading)."""

    u_s: float = dataclasses.field(default=0.3, metadata={"vector": False, "rule": "positive",
                                                          "doc": "Remark 1 limit of L|x|^(L-1) x_dot"})
    delta: float = dataclasses.field(default=0.8, metadata={"vector": False, "rule": "positive",
                                                            "doc": "Remark 2 saturation width"})
    sat_mode: str = dataclasses.field(default="clip", metadata={"vector": False, "rule": "choice",
                                                                "choices": SAT_MODES,
                                                                "doc": "Remark 2: clip (Eq. 54) or boundary_layer"})


#: A gain's rule (its field's ``metadata["rule"]``): the test of its values and the words of a refusal.
GAIN_RULES: dict[str, tuple[Callable[[np.ndarray], np.ndarray], str]] = {
    "positive": (lambda v: v > 0, "> 0"),
    "nonnegative": (lambda v: v >= 0, ">= 0"),
    "unit_open": (lambda v: (v > 0) & (v < 1), "in (0, 1)"),
    "unit_halfopen": (lambda v: (v >= 0) & (v < 1), "in [0, 1)"),
    "order": (lambda v: (v >= 1) & (v <= 12) & (v == np.round(v)), "an integer in 1..12"),
}


def _check_rule(name: str, values: np.ndarray, rule: str) -> None:
    if not np.all(np.isfinite(values)):
        raise GainError(f"{name} must be finite, got {values.tolist()}")
    ok, text = GAIN_RULES[rule]
    if not np.all(ok(values)):
        raise GainError(f"{name} must be {text}, got {values.tolist()}")


def gain_allowed(meta: Mapping[str, Any]) -> str:
    """What a gain with field metadata ``meta`` may hold, in words (its declaration's ``allowed``)."""
    if meta["rule"] == "choice":
        return "one of " + ", ".join(meta["choices"])
    shape = "per joint (a list, or one value for every joint)" if meta["vector"] else "a scalar"
    return f"{shape}, {GAIN_RULES[meta['rule']][1]}"


def gain_ok(meta: Mapping[str, Any], raw: Any) -> bool:
    """Whether ``raw`` is a value the gain with metadata ``meta`` allows (the joints' count aside:
    :func:`build_gains` checks a vector's length against the arm); the same tests as :func:`build_gains`."""
    if meta["rule"] == "choice":
        return raw in meta["choices"]
    items = raw if isinstance(raw, (list, tuple)) and meta["vector"] else [raw]
    if not items or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in items):
        return False
    values = np.asarray(items, dtype=float)
    return bool(np.all(np.isfinite(values)) and np.all(GAIN_RULES[meta["rule"]][0](values)))


def build_gains(cls: type, prefix: str, flat: dict[str, Any], n: int):
    """Instantiate gains dataclass ``cls`` from flat ``{prefix.name: value}`` (defaults elsewhere).

    Vectors become float arrays of shape (n,) (a single value is broadcast); every value is
    checked against its rule. Unknown keys under ``prefix.`` are refused.
    """
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = [k for k in flat if k.startswith(prefix + ".") and k[len(prefix) + 1:] not in fields]
    if unknown:
        raise GainError(f"unknown gain(s) {unknown} for {prefix}; valid: {sorted(fields)}")
    values = {}
    for name, f in fields.items():
        key = f"{prefix}.{name}"
        raw = flat.get(key, f.default)
        meta = f.metadata
        if meta["rule"] == "choice":
            if raw not in meta["choices"]:
                raise GainError(f"{key} must be one of {list(meta['choices'])}, got {raw!r}")
            values[name] = raw
            continue
        try:
            arr = np.atleast_1d(np.asarray(raw, dtype=float))
        except (TypeError, ValueError):
            raise GainError(f"{key} must be numeric, got {raw!r}") from None
        if meta["vector"]:
            if arr.size == 1:
                arr = np.full(n, arr[0])
            if arr.shape != (n,):
                raise GainError(f"{key} must have {n} values (one per joint) or 1, got {arr.size}")
            _check_rule(key, arr, meta["rule"])
            values[name] = arr
        else:
            if arr.size != 1:
                raise GainError(f"{key} must be a single number, got {arr.tolist()}")
            _check_rule(key, arr, meta["rule"])
            values[name] = float(arr[0])
    return cls(**values)


def is_batchable(cls: type) -> bool:
    """Whether law class ``cls`` itself declares that its step works on batches (see :class:`ControlLaw`)."""
    return bool(vars(cls).get("batchable", False))


class ControlLaw(ABC):
    """A control law with explicit state.

    ``step(t, q, q_dot, ref)`` maps one sample to the torque held until the next sample;
    ``reset()`` returns the state to its initial value (the next step re-initialises from the
    state it sees); ``signals()`` reads out the internal signals of the last step (for Figures 4
    and 5).

    Batches: the built-in laws are written on arrays of shape (..., n), so that one instance steps B
    runs at once (:meth:`batched`: q, q_dot, the reference and the torque of shape (B, n), M of shape
    (B, n, n), each row its own run); a single run is the law with ``batch = ()``. Rows never mix (no
    reduction over the leading axis), and each row has the bits of the single run of the same inputs.
    A class says so by declaring ``batchable = True`` itself (:func:`is_batchable`: not inherited, so
    a plugin that overrides ``step`` with (n,)-only arithmetic, where ``m @ x`` would pair the wrong
    axes of a batch, runs alone until it declares it).

    Time: ``ts`` is the control period the law is designed for; ``dt`` is the time since the
    previous sample, over which a law with integrators (observer, weights, integrals) advances
    them at the start of a step (:meth:`step_over` sets it; ``ts`` in lockstep, where every sample
    is one period after the last; see docs/errata-resolutions.md, "the period").
    """

    name: ClassVar[str]
    equations: ClassVar[str]
    Gains: ClassVar[type]
    batchable: ClassVar[bool] = False
    #: A variant names the law it modifies: the benchmark shows it in that law's group, not as a rank of its own.
    base_law: ClassVar[str | None] = None
    batch: tuple[int, ...] = ()

    def __init__(self, model: RobotModel, gains, ts: float):
        if not (math.isfinite(ts) and ts > 0):
            raise GainError(f"control period must be > 0, got {ts}")
        self.model, self.gains, self.ts, self.n = model, gains, ts, model.n
        self.dt = ts
        self._signals: dict[str, np.ndarray] = {}

    def step_over(self, period: float, t: float, q: np.ndarray, qd: np.ndarray, ref: Reference) -> np.ndarray:
        """:meth:`step` for a sample ``period`` seconds after the previous one (``dt``)."""
        self.dt = period
        return self.step(t, q, qd, ref)

    @abstractmethod
    def step(self, t: float, q: np.ndarray, qd: np.ndarray, ref: Reference) -> np.ndarray:
        """Torque tau(t), shape (n,)."""

    def reset(self) -> None:
        """Back to the initial state (arrays of the batch's shape: see :meth:`batched`)."""
        self._signals = {}

    def batched(self, size: int) -> ControlLaw:
        """This law stepping ``size`` runs at once (inputs of shape (size, n)); reset. Returns self."""
        self.batch = (int(size),)
        self.reset()
        return self

    def zeros(self, *shape: int) -> np.ndarray:
        """A state array of the batch's leading shape: zeros of shape (*batch, *shape)."""
        return np.zeros((*self.batch, *shape))

    def signals(self) -> dict[str, np.ndarray]:
        """Internal signals of the last step: name -> array (shape given per law)."""
        return self._signals

    def state_arrays(self) -> dict[str, np.ndarray]:
        """The law's persistent state, name -> array (views: writing into them sets the state)."""
        return {}

    def take_state_from(self, other: ControlLaw) -> None:
        """Continue from ``other``'s state (same law, new gains): copy arrays whose shapes match."""
        mine = self.state_arrays()
        for name, value in other.state_arrays().items():
            if name in mine and mine[name].shape == value.shape:
                mine[name][...] = value
