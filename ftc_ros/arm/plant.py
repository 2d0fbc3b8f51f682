"""The simulated arm: Eq. 3 with the uncertainty of Eq. 46 and the actuator faults of Eq. 2.

    M(q) q_ddot + H(q, q_dot) + Xi(q, q_dot) = (I - rho(t)) tau + f(t)          (Eq. 3)

Fixed-step RK4 (default 0.1 ms) under a zero-order hold of the commanded torque over one
control period (default 1 ms). Faults are evaluated at the integrator's stage times. The RK4
loop runs compiled (:mod:`ftc_ros.native`, Pinocchio's C++ ABA) when that library is built, else
in numpy; both do the same arithmetic in the same order. With ``engine="mujoco"`` the same RK4,
faults, uncertainty and saturation run around MuJoCo's forward dynamics instead of Pinocchio's
(:mod:`ftc_ros.arm.engines`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..native import NativeIntegrator
from ..wire.timebase import ns_to_seconds, seconds_to_ns
from .engines import ENGINES, MujocoDynamics
from .faults import BatchFaults, FaultSet
from .linalg import solve
from .model import RobotModel
from .uncertainty import Uncertainty


class Plant:
    """Arm state (q, q_dot) at sample k; ``advance(tau)`` moves it to sample k + 1."""

    def __init__(self, model: RobotModel, faults: FaultSet | None = None, uncertainty: Uncertainty | None = None,
                 control_period: float = 1e-3, integration_step: float = 1e-4,
                 q0: np.ndarray | None = None, qd0: np.ndarray | None = None, engine: str = "pinocchio",
                 mjcf_path: str | None = None, payload_scale: float = 1.0):
        if not (np.isfinite(payload_scale) and payload_scale > 0):
            raise ValueError(f"payload_scale must be > 0, got {payload_scale}")
        if payload_scale != 1.0 and engine == "mujoco":
            raise ValueError("payload_scale acts on the Pinocchio model: with engine mujoco, change the MJCF")
        self.payload_scale = float(payload_scale)
        model = model.with_payload(self.payload_scale)   # the plant's own arm; the laws keep the URDF's
        self.model, self.n = model, model.n
        self.faults = faults or FaultSet()
        self.period_ns = seconds_to_ns(control_period)
        if self.period_ns <= 0:
            raise ValueError(f"control_period must be > 0, got {control_period}")
        if not integration_step > 0:
            raise ValueError(f"integration_step must be > 0, got {integration_step}")
        self.substeps = max(1, int(round(control_period / integration_step)))
        self.h = ns_to_seconds(self.period_ns) / self.substeps
        self._stage_offsets = (0.5 * self.h) * np.arange(2 * self.substeps + 1)   # RK4 stage times in a period
        self.set_uncertainty(uncertainty)
        self._pin_model, self._pin_data = model.model, model.model.createData()
        if engine not in ENGINES:
            raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
        self.engine = engine
        self._mujoco = (MujocoDynamics(model.urdf_path, model.joint_names, mjcf_path, model.locked_joints)
                        if engine == "mujoco" else None)
        self._native = NativeIntegrator.create(model.model) if engine in ("pinocchio", "serial") else None
        if engine == "serial" and (self._native is None or not self._native.use_serial(True)):
            raise ValueError("engine serial needs the compiled step (python -m ftc_ros.native) and an arm of "
                             "revolute joints only; use engine pinocchio")
        self.q0 = np.zeros(self.n) if q0 is None else np.asarray(q0, float).copy()
        self.qd0 = np.zeros(self.n) if qd0 is None else np.asarray(qd0, float).copy()
        self.saturation: np.ndarray | None = None   # effort limits (n,), or None: no saturation
        self.reset()

    def use_numpy_integrator(self) -> None:
        """Integrate with the numpy RK4 from now on, not the compiled step (the same arithmetic: a
        benchmark's comparison, ``ftc-ros bench core``)."""
        self._native = None

    def set_saturation(self, limits: np.ndarray | None) -> None:
        """Saturate the delivered torque at +-``limits`` (Nm, shape (n,)), or not (None)."""
        self.saturation = None if limits is None else np.asarray(limits, float).copy()

    def _saturate(self, loads: np.ndarray) -> np.ndarray:
        """The actuators' limit on the delivered torque (after the fault); counts the saturated periods
        and the peak demand per joint. Rows of ``loads``: stage times; columns: joints."""
        demand = np.abs(loads).max(axis=0)
        np.maximum(self.peak_demand, demand, out=self.peak_demand)
        if np.any(demand > self.saturation):
            self.saturated_periods += 1
            return np.clip(loads, -self.saturation, self.saturation)
        return loads

    def set_uncertainty(self, uncertainty: Uncertainty | None) -> None:
        """Switch the Eq. 46 term on (an :class:`Uncertainty`) or off (None)."""
        self.uncertainty = uncertainty
        unc = uncertainty or Uncertainty.none(self.n)
        self._coulomb, self._viscous = unc.coulomb, unc.viscous

    def reset(self) -> None:
        """Back to q0, q_dot0 at sample 0; the saturation's counters cleared."""
        self.k = 0
        self.q, self.qd = self.q0.copy(), self.qd0.copy()
        self.saturated_periods, self.peak_demand = 0, np.zeros(self.n)

    @property
    def time_ns(self) -> int:
        """Sim time of sample k in integer nanoseconds (k periods)."""
        return self.k * self.period_ns

    @property
    def time(self) -> float:
        """Sim time of sample k in seconds."""
        return ns_to_seconds(self.time_ns)

    def delivered(self, t: float, tau: np.ndarray) -> np.ndarray:
        """Torque the actuators deliver at time t for command tau (Eq. 2, then the saturation if on)."""
        out = self.faults.delivered(t, tau)
        return out if self.saturation is None else np.clip(out, -self.saturation, self.saturation)

    def derivative(self, x: np.ndarray, load: np.ndarray) -> np.ndarray:
        """d/dt [q, q_dot] of Eq. 3 for state x = [q, q_dot] (2n,) and delivered torque ``load``."""
        n = self.n
        q, qd = x[:n], x[n:]
        xi = self._coulomb * np.sign(q) + self._viscous * qd
        if self._mujoco is not None:
            return np.concatenate((qd, self._mujoco.qdd(q, qd, load - xi)))
        return np.concatenate((qd, pin.aba(self._pin_model, self._pin_data, q, qd, load - xi)))

    def advance(self, tau: np.ndarray) -> None:
        """Integrate one control period with tau held (RK4, ``substeps`` steps).

        The delivered torque (Eq. 2) is evaluated once per period at all the RK4 stage times
        t_k + i h / 2, i = 0..2 * substeps.
        """
        h, m = self.h, self.substeps
        stages = self.time + self._stage_offsets
        loads = self.faults.delivered_table(stages, np.asarray(tau, float))
        if self.saturation is not None:
            loads = self._saturate(loads)
        locked = self.faults.locked_at(self.time) if self.faults.locks else ()
        if locked:
            self._advance_locked(loads, locked)
            return
        if self._native is not None:
            self.q, self.qd = self._native.advance(self.q, self.qd, loads, self._coulomb, self._viscous, h, m)
            self.k += 1
            return
        self._rk4(self.derivative, loads)

    def _rk4(self, f, loads: np.ndarray) -> None:
        """``substeps`` RK4 steps of ``h`` of x' = f(x, load) from [q, q_dot], the load at the stage
        times from ``loads`` (the numpy integrator: the same arithmetic as the compiled step)."""
        h, m = self.h, self.substeps
        x, half, sixth = np.concatenate((self.q, self.qd)), 0.5 * h, h / 6.0
        for j in range(m):
            mid = loads[2 * j + 1]
            k1 = f(x, loads[2 * j])
            k2 = f(x + half * k1, mid)
            k3 = f(x + half * k2, mid)
            k4 = f(x + h * k3, loads[2 * j + 2])
            x = x + sixth * (k1 + 2.0 * (k2 + k3) + k4)
        self.q, self.qd = x[: self.n].copy(), x[self.n:].copy()
        self.k += 1

    def _advance_locked(self, loads: np.ndarray, locked: list[int]) -> None:
        """One period with the joints ``locked`` held by their brakes (``fault.kind: locked``): their
        velocity is zero and stays zero, their position stays, and the free joints r move by
        M_rr(q) q_ddot_r = tau_r - Xi_r - H_r(q, q_dot) (the constraint forces on the locked joints
        are the brakes'). The same RK4 as :meth:`advance`, in numpy (the compiled step has no brake)."""
        n = self.n
        free = np.array([i for i in range(n) if i not in locked])
        block = np.ix_(free, free)
        self.qd = self.qd.copy()
        self.qd[locked] = 0.0

        def f(x: np.ndarray, load: np.ndarray) -> np.ndarray:
            q, qd = x[:n], x[n:]
            mass, bias = (self._mujoco.terms(q, qd) if self._mujoco is not None
                          else self.model.inertia_and_bias(q, qd))
            xi = self._coulomb * np.sign(q) + self._viscous * qd
            qdd = np.zeros(n)
            qdd[free] = solve(mass[block], (load - xi - bias)[free])   # np.linalg.solve's LAPACK call and bits
            return np.concatenate((qd, qdd))
        self._rk4(f, loads)

    @property
    def backend(self) -> str:
        """``native`` (compiled RK4 step around Pinocchio), ``serial`` (compiled, the package's own ABA),
        ``numpy`` (Pinocchio) or ``mujoco``."""
        if self._mujoco is not None:
            return "mujoco"
        if self.engine == "serial":
            return "serial"
        return "numpy" if self._native is None else "native"

    def hold(self) -> None:
        """Brake: one control period passes with the arm held still."""
        self.qd = np.zeros(self.n)
        self.k += 1


class PlantBatch:
    """B plants of one arm, one control period and one integration step (each with its own faults,
    uncertainty, saturation and q(0)) advanced together: Eq. 2 for all of them in one array
    expression (:class:`~ftc_ros.arm.faults.BatchFaults`), the saturation over the batch, and the
    compiled RK4 step over all rows in one call. Each row has the bits of its own
    :meth:`Plant.advance` (a test pins it); a row whose joint a brake holds (``fault.kind: locked``)
    takes its plant's own step for that period, and without the compiled step every row does.

    The state is ``q``, ``qd`` (B, n); :meth:`finish` writes it, the sample count and the saturation's
    counters back into the plants, whose summaries then read as after single runs.
    """

    def __init__(self, plants: list[Plant]):
        first = plants[0]
        if any(p.model is not first.model and p.model.urdf_digest != first.model.urdf_digest for p in plants):
            raise ValueError("a batch of plants needs one robot")
        if any((p.period_ns, p.substeps, p.engine) != (first.period_ns, first.substeps, first.engine) for p in plants):
            raise ValueError("a batch of plants needs one control period, integration step and engine")
        self.plants, self.n, self.rows = plants, first.n, len(plants)
        self.period_ns, self.substeps, self.h = first.period_ns, first.substeps, first.h
        self._offsets = first._stage_offsets
        self.k = 0
        self.x = np.ascontiguousarray(np.stack([np.concatenate((p.q, p.qd)) for p in plants]))
        self.faults = BatchFaults([p.faults for p in plants])
        self.locking = [r for r, p in enumerate(plants) if p.faults.locks]
        self.coulomb = np.ascontiguousarray(np.stack([np.broadcast_to(p._coulomb, (self.n,)) for p in plants]), float)
        self.viscous = np.ascontiguousarray(np.stack([np.broadcast_to(p._viscous, (self.n,)) for p in plants]), float)
        self.limited = np.array([p.saturation is not None for p in plants])
        self.limits = np.stack([p.saturation if p.saturation is not None else np.full(self.n, np.inf) for p in plants])
        self.peak_demand = np.zeros((self.rows, self.n))
        self.saturated_periods = np.zeros(self.rows, int)
        self._native = first._native

    @property
    def q(self) -> np.ndarray:
        """Joint positions, (B, n) (a view of the state)."""
        return self.x[:, : self.n]

    @property
    def qd(self) -> np.ndarray:
        """Joint velocities, (B, n) (a view of the state)."""
        return self.x[:, self.n:]

    @property
    def time_ns(self) -> int:
        """Sim time of sample k in integer nanoseconds (every row's)."""
        return self.k * self.period_ns

    def advance(self, tau: np.ndarray) -> np.ndarray:
        """Every row over one control period with its torque (B, n) held; returns the torque the
        actuators deliver at the start of the period (Eq. 2, saturated), (B, n)."""
        stages = ns_to_seconds(self.time_ns) + self._offsets
        loads = self.faults.tables(stages, np.asarray(tau, float))
        if self.limited.any():
            loads = self._saturate(loads)
        own = self._own_steps(stages[0])
        if self._native is not None and own:
            self._native_except(loads, own)
        elif self._native is not None:
            self._native.advance_batch(self.x, loads, self.coulomb, self.viscous, self.h, self.substeps)
        for r in (own if self._native is not None else range(self.rows)):
            self._own_step(r, loads[r])
        self.k += 1
        return loads[:, 0]

    def _own_steps(self, t: float) -> list[int]:
        """The rows that take their plant's own step this period (a brake holds one of their joints)."""
        return [r for r in self.locking if self.plants[r].faults.locked_at(t)]

    def _native_except(self, loads: np.ndarray, own: list[int]) -> None:
        keep = np.setdiff1d(np.arange(self.rows), own)
        x = np.ascontiguousarray(self.x[keep])
        self._native.advance_batch(x, np.ascontiguousarray(loads[keep]), np.ascontiguousarray(self.coulomb[keep]),
                                   np.ascontiguousarray(self.viscous[keep]), self.h, self.substeps)
        self.x[keep] = x

    def _own_step(self, r: int, loads: np.ndarray) -> None:
        """Row r by its plant's own step (the brake's, or the numpy integrator's), from the batch's state."""
        plant, n = self.plants[r], self.n
        plant.q, plant.qd, plant.k = self.x[r, :n].copy(), self.x[r, n:].copy(), self.k
        locked = plant.faults.locked_at(plant.time) if plant.faults.locks else ()
        if locked:
            plant._advance_locked(loads, locked)
        else:
            plant._rk4(plant.derivative, loads)
        self.x[r, :n], self.x[r, n:] = plant.q, plant.qd

    def _saturate(self, loads: np.ndarray) -> np.ndarray:
        """:meth:`Plant._saturate` for every row with effort limits (the others are left as they are)."""
        demand = np.abs(loads).max(axis=1)
        np.maximum(self.peak_demand, demand, out=self.peak_demand, where=self.limited[:, None])
        over = self.limited & np.any(demand > self.limits, axis=1)
        if over.any():
            self.saturated_periods += over
            loads[over] = np.clip(loads[over], -self.limits[over, None, :], self.limits[over, None, :])
        return loads

    def delivered(self, t: float, tau: np.ndarray) -> np.ndarray:
        """Each row's :meth:`Plant.delivered` for its torque (B, n) at time ``t`` (a last sample, not stepped)."""
        return np.stack([p.delivered(t, row) for p, row in zip(self.plants, tau)])

    def brake(self, rows: np.ndarray, q: np.ndarray) -> None:
        """The safety brake on ``rows`` (mask): back to positions ``q`` (B, n), velocity zero."""
        self.x[rows, : self.n] = q[rows]
        self.x[rows, self.n:] = 0.0

    def finish(self) -> None:
        """The batch's state, sample count and saturation counters into each plant."""
        n = self.n
        for r, plant in enumerate(self.plants):
            plant.q, plant.qd, plant.k = self.x[r, :n].copy(), self.x[r, n:].copy(), self.k
            if plant.saturation is not None:
                plant.peak_demand = self.peak_demand[r].copy()
                plant.saturated_periods = int(self.saturated_periods[r])


class OnePlant:
    """One :class:`Plant` seen as a batch of one row: what :class:`PlantBatch` offers, (1, n) arrays, for the
    closed loop and the safety brake that serve single runs and batches alike. Its plant steps itself
    (:meth:`Plant.advance`, any engine); nothing is copied back at :meth:`finish`."""

    rows = 1

    def __init__(self, plant: Plant):
        self.plant, self.n, self.period_ns = plant, plant.n, plant.period_ns

    @property
    def q(self) -> np.ndarray:
        """Joint positions, (1, n)."""
        return self.plant.q[None]

    @property
    def qd(self) -> np.ndarray:
        """Joint velocities, (1, n)."""
        return self.plant.qd[None]

    @property
    def k(self) -> int:
        """The plant's sample count."""
        return self.plant.k

    @property
    def time_ns(self) -> int:
        """The plant's sim time in integer nanoseconds."""
        return self.plant.time_ns

    def advance(self, tau: np.ndarray) -> np.ndarray:
        """One control period with ``tau`` (1, n) held; the torque delivered at its start, (1, n)."""
        delivered = self.plant.delivered(self.plant.time, tau[0])
        self.plant.advance(tau[0])
        return delivered[None]

    def delivered(self, t: float, tau: np.ndarray) -> np.ndarray:
        """:meth:`Plant.delivered` of ``tau`` (1, n), (1, n)."""
        return self.plant.delivered(t, tau[0])[None]

    def brake(self, rows: np.ndarray, q: np.ndarray) -> None:
        """The safety brake when ``rows[0]``: back to positions ``q`` (1, n), velocity zero."""
        if rows[0]:
            self.plant.q, self.plant.qd = q[0].copy(), np.zeros(self.n)

    def finish(self) -> None:
        """Nothing to write back: the plant stepped itself."""
