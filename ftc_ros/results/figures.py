"""The paper's Figures 3-5 (matplotlib, no screen needed): PNG at 300 dpi, PDF and SVG beside it.

Every function takes ``runs``: name -> an object with ``t`` (N,), ``e`` (N, n), ``law``,
``joint_names``, ``fault_onset``, ``signals`` (name -> (N, ...)) and optionally ``events``
(parameter changes while running, ``{"t", "node", "name", "value"}``): a
:class:`~ftc_ros.run.simulator.SimResult` or a run read back from a bag.

- Figure 3: |e_i| on a log axis, so that errors of 1e-5 rad and of 1 rad are read on one figure
  (the paper reads its panels at 1e-3..1e-4 rad), with a zoom on the onset.
- Figure 4: the paper's panels (a) conventional TSMC, (b) PFTC S-TSMC, (c) PFTC NN-S-TSMC, then
  AFTC S-TSMC as (d) and any other law after it.
- Figure 5: every weight in a colour of one colormap over its index, and the weight norm.

Onset and run-time events are labelled on every time axis; each figure has one legend.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from ..laws import LAW_TITLES  # noqa: E402

ZOOM_BEFORE_S, ZOOM_AFTER_S = 0.2, 1.5
DPI = 300
FORMATS = ("png", "pdf", "svg")
MAX_POINTS = 4000          # per drawn line: min/max envelope beyond this (keeps chatter visible)
LOG_FLOOR = 1e-12          # rad: |e| below this is drawn at it on the log axes
PANEL_ORDER = ("ftsmc", "aftc_stsmc", "pftc_stsmc", "nn_stsmc")   # Fig. 4's panels in Table 2's column order
LAW_COLOURS = {"ftsmc": "tab:red", "aftc_stsmc": "tab:green", "pftc_stsmc": "tab:orange", "nn_stsmc": "tab:blue"}


def _title(law: str) -> str:
    return LAW_TITLES.get(law, law)


def _colour(key: str, run, index: int) -> str:
    """The law's colour (the same on every figure), another for a run under another name."""
    return LAW_COLOURS.get(key, LAW_COLOURS.get(run.law, f"C{(index + 4) % 10}"))


def _label(key: str, run) -> str:
    """What ran: the law's title, or ``nn_stsmc -> aftc_stsmc at 12.3 s`` for a switched run."""
    title = getattr(run, "title", run.law)
    return _title(key) if title == run.law else title


def envelope(t: np.ndarray, y: np.ndarray, max_points: int = MAX_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """At most ``max_points`` points of (t, y): per bin its min and max, in time order; as is when short."""
    if t.size <= max_points:
        return t, y
    bins = max_points // 2
    edges = np.linspace(0, t.size, bins + 1).astype(int)
    tt, yy = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        seg = y[a:b]
        i, j = int(np.argmin(seg)), int(np.argmax(seg))
        for k in sorted((i, j)):
            tt.append(t[a + k])
            yy.append(seg[k])
    return np.asarray(tt), np.asarray(yy)


def _onsets(runs: dict) -> list[float]:
    """The fault onsets that fall within their run (a run that ends before its fault has none to show:
    no empty zoom panel, no marker stretching the time axis)."""
    return sorted({r.fault_onset for r in runs.values()
                   if r.fault_onset is not None and len(r.t) and r.t[0] <= r.fault_onset <= r.t[-1]})


def _mark_time(ax, runs: dict, window: tuple[float, float] | None = None, label: bool = True) -> None:
    """Fault onset(s) as dotted lines, run-time parameter changes as dashed ones, each labelled."""
    lo, hi = window or (-np.inf, np.inf)
    for onset in _onsets(runs):
        if lo <= onset <= hi:
            ax.axvline(onset, color="k", ls=":", lw=0.9)
            if label:
                ax.annotate(f"fault onset {onset:g} s", (onset, 1.0), xycoords=("data", "axes fraction"),
                            xytext=(3, -10), textcoords="offset points", fontsize=7)
    for run in runs.values():
        for e in run.events:
            if lo <= e["t"] <= hi:
                ax.axvline(e["t"], color="0.35", ls="--", lw=0.8)
                if label:
                    what = f"-> {e['value']}" if e["name"] == "control_law" else f"{e['name']} = {e['value']}"
                    ax.annotate(what, (e["t"], 0.0), xycoords=("data", "axes fraction"), xytext=(3, 4),
                                textcoords="offset points", fontsize=7, rotation=90, color="0.25")


def _legend_handles(runs: dict) -> list[Line2D]:
    handles = [Line2D([], [], color="k", ls=":", label="fault onset")] if _onsets(runs) else []
    if any(r.events for r in runs.values()):
        handles.append(Line2D([], [], color="0.35", ls="--", label="parameter change while running"))
    return handles


def fig3_tracking_errors(runs: dict, path: Path) -> Path:
    """Fig. 3: |e_i(t)| per joint for every law on a log axis, with a zoom on the fault onset (right)."""
    first = next(iter(runs.values()))
    n, onsets = len(first.joint_names), _onsets(runs)
    cols = 2 if onsets else 1
    fig, axes = plt.subplots(n, cols, figsize=(6.5 * cols, 2.3 * n + 0.8), squeeze=False)
    lines = []
    for index, (key, run) in enumerate(runs.items()):
        colour = _colour(key, run, index)
        for i in range(n):
            err = np.maximum(np.abs(run.e[:, i]), LOG_FLOOR)
            line, = axes[i, 0].semilogy(*envelope(run.t, err), lw=0.7, color=colour)
            if cols == 2:
                win = (run.t >= onsets[0] - ZOOM_BEFORE_S) & (run.t <= onsets[-1] + ZOOM_AFTER_S)
                axes[i, 1].semilogy(*envelope(run.t[win], err[win]), lw=0.8, color=colour)
        line.set_label(_label(key, run))
        lines.append(line)
    for i, name in enumerate(first.joint_names):
        axes[i, 0].set_ylabel(f"|e_{i + 1}| [rad]\n({name})")
        for c, ax in enumerate(axes[i]):
            ax.grid(alpha=0.3, which="both", lw=0.4)
            window = (onsets[0] - ZOOM_BEFORE_S, onsets[-1] + ZOOM_AFTER_S) if c == 1 else None
            _mark_time(ax, runs, window, label=(i == 0))
    axes[0, 0].set_title("Tracking error |e| = |q_d - q|")
    if cols == 2:
        axes[0, 1].set_title(f"Zoom on the fault onset (t = {', '.join(f'{o:g}' for o in onsets)} s)")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.legend(handles=lines + _legend_handles(runs), loc="lower center", ncol=min(6, len(lines) + 2), fontsize=8,
               frameon=False)
    return _save(fig, path, bottom=0.45 / (2.3 * n + 0.8))


def _panel_order(runs: dict) -> list[str]:
    keys = list(runs)
    known = [k for law in PANEL_ORDER for k in keys if runs[k].law == law]
    return list(dict.fromkeys(known + keys))


def fig4_synchronization(runs: dict, path: Path) -> Path:
    """Fig. 4: the joints' errors side by side, one panel per law, in Table 2's order: (a) conventional
    TSMC, (b) AFTC S-TSMC, (c) PFTC S-TSMC, (d) PFTC NN-S-TSMC, then any other law (the paper's
    figure shows (a) TSMC, (b) PFTC, (c) NN; the tables and this figure read in one order)."""
    order = _panel_order(runs)
    fig, axes = plt.subplots(len(order), 1, figsize=(8, 2.3 * len(order) + 0.7), squeeze=False, sharex=True)
    first = runs[order[0]]
    for k, (ax, key) in enumerate(zip(axes[:, 0], order)):
        run = runs[key]
        for i in range(run.e.shape[1]):
            ax.plot(*envelope(run.t, run.e[:, i]), lw=0.7, color=f"C{i}")
        ax.set_title(f"({chr(ord('a') + k)}) {_label(key, run)}", loc="left", fontsize=10)
        ax.set_ylabel("e [rad]")
        ax.grid(alpha=0.3, lw=0.4)
        _mark_time(ax, {key: run}, label=(k == 0))
    axes[-1, 0].set_xlabel("t [s]")
    handles = [Line2D([], [], color=f"C{i}", label=f"e_{i + 1} ({name})") for i, name in enumerate(first.joint_names)]
    fig.legend(handles=handles + _legend_handles(runs), loc="lower center", ncol=len(handles) + 2, fontsize=8,
               frameon=False)
    return _save(fig, path, bottom=0.4 / (2.3 * len(order) + 0.7))


def fig5_weights(run, path: Path) -> Path:
    """Fig. 5: the online-updated ONN weights W_i(t), one panel per joint, each weight coloured by
    its index on one colormap (colour bar), and the weight norms ||W_i|| in the last panel."""
    w = run.signals["weights"]  # (N, n, m)
    t = getattr(run, "signal_times", {}).get("weights", run.t)
    n, m = w.shape[1], w.shape[2]
    cmap = plt.get_cmap("viridis")
    fig, axes = plt.subplots(n + 1, 1, figsize=(8.5, 2.0 * (n + 1) + 0.4), squeeze=False, sharex=True,
                             layout="constrained")
    for i in range(n):
        ax = axes[i, 0]
        for k in range(m):
            ax.plot(*envelope(t, w[:, i, k]), lw=0.7, color=cmap(k / max(1, m - 1)))
        ax.set_ylabel(f"W_{i + 1} [Nm]")
        ax.grid(alpha=0.3, lw=0.4)
        _mark_time(ax, {"run": run}, label=(i == 0))
    norms = np.linalg.norm(w, axis=2)
    for i in range(n):
        axes[n, 0].plot(*envelope(t, norms[:, i]), lw=0.9, color=f"C{i}", label=f"||W_{i + 1}||")
    axes[n, 0].set_ylabel("||W_i|| [Nm]")
    axes[n, 0].grid(alpha=0.3, lw=0.4)
    axes[n, 0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)   # beside: no
    # curve hidden under it
    _mark_time(axes[n, 0], {"run": run}, label=False)
    axes[0, 0].set_title("Online-updated weights of the Chebyshev network (PFTC NN-S-TSMC)")
    axes[-1, 0].set_xlabel("t [s]")
    order = int(round(np.sqrt(m))) - 1
    bar = fig.colorbar(plt.cm.ScalarMappable(norm=plt.Normalize(0, m - 1), cmap=cmap), ax=axes[:n, 0].tolist(),
                       fraction=0.03, pad=0.01)
    bar.set_label(f"weight index k = {order + 1} a + b of T_a(eps) T_b(eps_dot)", fontsize=8)
    return _save(fig, path, tight=False)


def write_figures(runs: dict, out_dir: Path) -> list[Path]:
    """Figures 3, 4 (and 5 when an NN run is present) into ``out_dir``, each as PNG, PDF and SVG;
    returns the PNG paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [fig3_tracking_errors(runs, out_dir / "fig3_tracking_errors.png"),
             fig4_synchronization(runs, out_dir / "fig4_synchronization.png")]
    nn = [run for run in runs.values() if "weights" in run.signals]
    if nn:
        paths.append(fig5_weights(nn[0], out_dir / "fig5_nn_weights.png"))
    return paths


def _save(fig, path: Path, bottom: float = 0.0, tight: bool = True) -> Path:
    if tight:
        fig.tight_layout(rect=(0, bottom, 1, 1))
    for fmt in FORMATS:
        fig.savefig(path.with_suffix(f".{fmt}"), dpi=DPI)
    plt.close(fig)
    return path
