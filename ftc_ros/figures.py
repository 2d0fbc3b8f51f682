"""The paper's Figures 3-5 as PNG (matplotlib, no screen needed).

Every function takes ``runs``: law name -> an object with ``t`` (N,), ``e`` (N, n),
``joint_names``, ``fault_onset`` and ``signals`` (name -> (N, ...)); a
:class:`~ftc_ros.simulator.SimResult` or a run read back from a bag.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .laws import LAW_TITLES  # noqa: E402

ZOOM_BEFORE_S, ZOOM_AFTER_S = 0.2, 1.5


def _title(law: str) -> str:
    return LAW_TITLES.get(law, law)


def fig3_tracking_errors(runs: dict, path: Path) -> Path:
    """Fig. 3: e_i(t) per joint for every law, with a zoom on the fault onset (right column)."""
    first = next(iter(runs.values()))
    n, onset = len(first.joint_names), first.fault_onset
    cols = 2 if onset is not None else 1
    fig, axes = plt.subplots(n, cols, figsize=(7 * cols, 2.6 * n), squeeze=False)
    for law, run in runs.items():
        for i in range(n):
            axes[i, 0].plot(run.t, run.e[:, i], lw=0.8, label=_title(law))
            if cols == 2:
                win = (run.t >= onset - ZOOM_BEFORE_S) & (run.t <= onset + ZOOM_AFTER_S)
                axes[i, 1].plot(run.t[win], run.e[win, i], lw=0.9, label=_title(law))
    for i, name in enumerate(first.joint_names):
        axes[i, 0].set_ylabel(f"e_{i + 1} [rad] ({name})")
        for ax in axes[i]:
            ax.grid(alpha=0.3)
            if onset is not None:
                ax.axvline(onset, color="k", ls=":", lw=0.8)
    axes[0, 0].set_title("Tracking error e = q_d - q")
    if cols == 2:
        axes[0, 1].set_title(f"Zoom on the fault onset (t = {onset:g} s)")
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, -1].set_xlabel("t [s]")
    axes[0, -1].legend(fontsize=8)
    return _save(fig, path)


def fig4_synchronization(runs: dict, path: Path) -> Path:
    """Fig. 4: the joints' errors side by side per law (do they move together?)."""
    fig, axes = plt.subplots(len(runs), 1, figsize=(8, 2.6 * len(runs)), squeeze=False, sharex=True)
    for ax, (law, run) in zip(axes[:, 0], runs.items()):
        for i, name in enumerate(run.joint_names):
            ax.plot(run.t, run.e[:, i], lw=0.8, label=f"e_{i + 1} ({name})")
        ax.set_title(f"Synchronization performance: {_title(law)}")
        ax.set_ylabel("e [rad]")
        ax.grid(alpha=0.3)
        if run.fault_onset is not None:
            ax.axvline(run.fault_onset, color="k", ls=":", lw=0.8)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("t [s]")
    return _save(fig, path)


def fig5_weights(run, path: Path) -> Path:
    """Fig. 5: the online-updated ONN weights W_i(t), one panel per joint."""
    w = run.signals["weights"]  # (N, n, m)
    t = getattr(run, "signal_times", {}).get("weights", run.t)
    n = w.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(8, 2.4 * n), squeeze=False, sharex=True)
    for i in range(n):
        axes[i, 0].plot(t, w[:, i, :], lw=0.7)
        axes[i, 0].set_ylabel(f"W_{i + 1}")
        axes[i, 0].grid(alpha=0.3)
        if run.fault_onset is not None:
            axes[i, 0].axvline(run.fault_onset, color="k", ls=":", lw=0.8)
    axes[0, 0].set_title("Online-updated weights of the Chebyshev network (PFTC NN-S-TSMC)")
    axes[-1, 0].set_xlabel("t [s]")
    return _save(fig, path)


def write_figures(runs: dict, out_dir: Path) -> list[Path]:
    """Figures 3, 4 (and 5 when an NN run is present) into ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [fig3_tracking_errors(runs, out_dir / "fig3_tracking_errors.png"),
             fig4_synchronization(runs, out_dir / "fig4_synchronization.png")]
    nn = [run for run in runs.values() if "weights" in run.signals]
    if nn:
        paths.append(fig5_weights(nn[0], out_dir / "fig5_nn_weights.png"))
    return paths


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
