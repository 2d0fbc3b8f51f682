"""The compiled plant step (``plant_step.cpp``): RK4 of Eq. 3 with Pinocchio's C++ ABA, from Python.

:class:`NativeIntegrator` takes a Pinocchio model (copied to C++ exactly: joint types, placements,
inertias, armature, gravity) and advances a state over one control period given the delivered
torques at the RK4 stage times. Its arithmetic is the one of :meth:`ftc_ros.arm.plant.Plant.advance`
in numpy, operation by operation, so both give the same numbers (a test pins it). The library is
built by ``python -m ftc_ros.native`` (``scripts/setup-venv`` runs it; ``setup.py`` tries it on
``colcon build`` and wheels); without it, or with ``FTC_ROS_NATIVE=0``, the plant integrates in
numpy. ``backend()`` says which one runs.
"""

from __future__ import annotations

import ctypes
import os
import time
from pathlib import Path

import numpy as np

from .build import LIBRARY_NAME

_KINDS = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2, "JointModelPX": 3, "JointModelPY": 4,
          "JointModelPZ": 5, "JointModelRevoluteUnaligned": 6, "JointModelPrismaticUnaligned": 7}
_lib = None
_tried = False
_DOUBLES = ctypes.POINTER(ctypes.c_double)


def library_path() -> Path:
    return Path(__file__).with_name(LIBRARY_NAME)


def _load():
    global _lib, _tried
    if _tried:
        return _lib
    _tried = True
    path = library_path()
    if os.environ.get("FTC_ROS_NATIVE", "1") == "0" or not path.is_file():
        return None
    import pinocchio  # noqa: F401 - loads libpinocchio_default, which the library links against
    lib = ctypes.CDLL(str(path))
    lib.ftc_plant_new.restype = ctypes.c_void_p
    lib.ftc_plant_new.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_int), ctypes.POINTER(ctypes.c_int),
                                  _DOUBLES, _DOUBLES]
    lib.ftc_plant_free.argtypes = [ctypes.c_void_p]
    lib.ftc_plant_advance.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p,
                                      ctypes.c_void_p, ctypes.c_double, ctypes.c_int, ctypes.c_void_p]
    lib.ftc_plant_advance.restype = None
    if hasattr(lib, "ftc_plant_advance_batch"):   # a library built before batches lacks it: rows one by one
        lib.ftc_plant_advance_batch.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p,
                                                ctypes.c_void_p, ctypes.c_void_p, ctypes.c_double, ctypes.c_int,
                                                ctypes.c_void_p]
        lib.ftc_plant_advance_batch.restype = None
    if hasattr(lib, "ftc_plant_use_serial"):
        lib.ftc_plant_use_serial.argtypes = [ctypes.c_void_p, ctypes.c_int]
        lib.ftc_plant_use_serial.restype = ctypes.c_int
        lib.ftc_serial_aba.argtypes = [ctypes.c_void_p] + [ctypes.c_void_p] * 4
        lib.ftc_serial_aba.restype = None
    if hasattr(lib, "ftc_terms_batch"):
        lib.ftc_terms_batch.argtypes = [ctypes.c_void_p, ctypes.c_int] + [ctypes.c_void_p] * 4
        lib.ftc_terms_batch.restype = None
    if hasattr(lib, "ftc_plant_batch_lanes"):
        lib.ftc_plant_batch_lanes.argtypes = []
        lib.ftc_plant_batch_lanes.restype = ctypes.c_int
    if hasattr(lib, "ftc_plant_aba_loop"):
        lib.ftc_plant_aba_loop.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int]
        lib.ftc_plant_aba_loop.restype = ctypes.c_double
    _lib = lib
    return lib


def backend() -> str:
    """``native`` when the compiled step is loaded, else ``numpy``."""
    return "native" if _load() is not None else "numpy"


def batch_lanes() -> int:
    """How many runs of a batch the serial engine steps per vector instruction on this CPU (1: row by
    row; 0: the compiled step is not loaded)."""
    lib = _load()
    if lib is None:
        return 0
    return int(lib.ftc_plant_batch_lanes()) if hasattr(lib, "ftc_plant_batch_lanes") else 1


def _model_arrays(model) -> tuple[list[int], list[int], np.ndarray] | None:
    """Joint parents, kinds and geometry rows for ``plant_step.cpp``; None for an unsupported joint."""
    parents, kinds, rows = [], [], []
    for i in range(1, model.njoints):
        joint = model.joints[i]
        kind = _KINDS.get(joint.shortname())
        if kind is None or joint.nq != 1:
            return None
        axis = np.asarray(joint.extract().axis, float) if kind >= 6 else np.zeros(3)
        placement, inertia = model.jointPlacements[i], model.inertias[i]
        i3 = inertia.inertia
        sym = [i3[0, 0], i3[0, 1], i3[1, 1], i3[0, 2], i3[1, 2], i3[2, 2]]   # Symmetric3's data order
        rows.append(np.concatenate((axis, placement.rotation.ravel(), placement.translation, [inertia.mass],
                                    inertia.lever, sym, [model.armature[model.idx_vs[i]]])))
        parents.append(int(model.parents[i]))
        kinds.append(kind)
    return parents, kinds, np.ascontiguousarray(rows, dtype=float)


class NativeIntegrator:
    """RK4 over one control period in C++; ``None`` from :meth:`create` when it cannot run."""

    def __init__(self, lib, handle, n: int):
        self._lib, self._handle, self.n = lib, handle, n
        self._x = np.zeros(2 * n)
        self._work = np.zeros(10 * n)
        self._x_ptr, self._work_ptr = self._x.ctypes.data, self._work.ctypes.data
        self._loads = np.zeros((0, n))
        self._coefficients: tuple = (None, None, 0, 0)   # (coulomb, viscous, their addresses)

    @classmethod
    def create(cls, model) -> NativeIntegrator | None:
        lib = _load()
        arrays = _model_arrays(model) if lib is not None else None
        if arrays is None:
            return None
        parents, kinds, geometry = arrays
        n = len(parents)
        gravity = np.concatenate((model.gravity.linear, model.gravity.angular))
        handle = lib.ftc_plant_new(n, (ctypes.c_int * n)(*parents), (ctypes.c_int * n)(*kinds),
                                   geometry.ctypes.data_as(_DOUBLES), gravity.ctypes.data_as(_DOUBLES))
        return cls(lib, handle, n) if handle else None

    def advance(self, q: np.ndarray, qd: np.ndarray, loads: np.ndarray, coulomb: np.ndarray, viscous: np.ndarray,
                h: float, substeps: int) -> tuple[np.ndarray, np.ndarray]:
        """(q, q_dot) after ``substeps`` RK4 steps of ``h``; ``loads`` (2 substeps + 1, n) C-contiguous."""
        n = self.n
        x = self._x
        x[:n], x[n:] = q, qd
        if self._loads.shape != loads.shape:   # buffers whose addresses are taken once (ctypes is slow at it)
            self._loads = np.zeros(loads.shape)
            self._loads_ptr = self._loads.ctypes.data
        self._loads[...] = loads
        c, v, c_ptr, v_ptr = self._coefficients
        if c is not coulomb or v is not viscous:
            c, v = np.ascontiguousarray(coulomb, float), np.ascontiguousarray(viscous, float)
            self._coefficients = (coulomb, viscous, c.ctypes.data, v.ctypes.data)
            self._keep = (c, v)
            c_ptr, v_ptr = self._coefficients[2:]
        self._lib.ftc_plant_advance(self._handle, self._x_ptr, self._loads_ptr, c_ptr, v_ptr, h, substeps,
                                    self._work_ptr)
        return x[:n].copy(), x[n:].copy()

    def advance_batch(self, x: np.ndarray, loads: np.ndarray, coulomb: np.ndarray, viscous: np.ndarray,
                      h: float, substeps: int) -> None:
        """Advance B states in place, each as :meth:`advance` would: ``x`` (B, 2n) [q, q_dot] rows,
        ``loads`` (B, 2 substeps + 1, n), ``coulomb`` and ``viscous`` (B, n); all float64, C-contiguous."""
        for a in (x, loads, coulomb, viscous):
            if a.dtype != np.float64 or not a.flags.c_contiguous:
                raise ValueError("advance_batch needs C-contiguous float64 arrays")
        rows = x.shape[0]
        if hasattr(self._lib, "ftc_plant_advance_batch"):
            self._lib.ftc_plant_advance_batch(self._handle, rows, x.ctypes.data, loads.ctypes.data, coulomb.ctypes.data,
                                              viscous.ctypes.data, h, substeps, self._work_ptr)
            return
        for r in range(rows):
            q, qd = self.advance(x[r, :self.n], x[r, self.n:], loads[r], coulomb[r], viscous[r], h, substeps)
            x[r, :self.n], x[r, self.n:] = q, qd

    def use_serial(self, on: bool = True) -> bool:
        """Stage evaluations by the library's own articulated-body algorithm for revolute trees (the
        ``serial`` engine: the same dynamics as Pinocchio's ABA in another order of operations) or by
        Pinocchio's; False when the serial one cannot run this model (a joint that is not revolute) or
        the library predates it."""
        if not hasattr(self._lib, "ftc_plant_use_serial"):
            return not on
        return bool(self._lib.ftc_plant_use_serial(self._handle, int(on)))

    def serial_qdd(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """q_ddot of the serial evaluation at (q, q_dot, tau) (for tests against Pinocchio's ABA)."""
        args = [np.ascontiguousarray(a, float) for a in (q, qd, tau)]
        out = np.empty(self.n)
        self._lib.ftc_serial_aba(self._handle, *(a.ctypes.data for a in args), out.ctypes.data)
        return out

    def terms_batch(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """(M(q), H(q, q_dot)) of B states (B, n), shapes (B, n, n) and (B, n), by the Pinocchio calls the
        Python model makes (the same bits); None with a library built before this call was."""
        if not hasattr(self._lib, "ftc_terms_batch"):
            return None
        q, qd = np.ascontiguousarray(q, float), np.ascontiguousarray(qd, float)
        rows, n = q.shape
        m, h = np.empty((rows, n, n)), np.empty((rows, n))
        self._lib.ftc_terms_batch(self._handle, rows, q.ctypes.data, qd.ctypes.data, m.ctypes.data, h.ctypes.data)
        return m, h

    def aba_seconds(self, q: np.ndarray, qd: np.ndarray, load: np.ndarray, count: int = 20000) -> float | None:
        """Wall seconds of one ABA call in C++ (``count`` calls in a loop), the floor of a period's cost;
        None with a library built before this measurement was."""
        if not hasattr(self._lib, "ftc_plant_aba_loop"):
            return None
        x, tau = np.ascontiguousarray(np.concatenate((q, qd)), float), np.ascontiguousarray(load, float)
        started = time.perf_counter()
        self._lib.ftc_plant_aba_loop(self._handle, x.ctypes.data, tau.ctypes.data, count)
        return (time.perf_counter() - started) / count

    def __del__(self):
        if getattr(self, "_handle", None):
            self._lib.ftc_plant_free(self._handle)
            self._handle = None
