"""docs/graph.png: the ROS graph of a run, drawn from the package's own topic table (ftc_ros/wire/topics.py):
the nodes, the topics between them, and who owns /clock. Regenerate with

    python scripts/draw_graph.py
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

NODES = {"/trajectory": (0.13, 0.68), "/controller": (0.5, 0.68), "/plant": (0.87, 0.68),
         "/recorder": (0.32, 0.16), "/foxglove": (0.68, 0.16)}
NOTES = {"/trajectory": "trajectory_node: Eq. 45", "/controller": "controller_node: control_law",
         "/plant": "plant_node: Pinocchio, faults", "/recorder": "recorder_node: MCAP bag",
         "/foxglove": "foxglove_node: live view"}
BLUE, GREY = "#1f4e99", "#888888"


def box(ax, name: str, xy: tuple[float, float], note: str) -> None:
    x, y = xy
    ax.add_patch(FancyBboxPatch((x - 0.1, y - 0.06), 0.2, 0.12, boxstyle="round,pad=0.01", fc="#e8f0fb", ec="#1f4e99"))
    ax.text(x, y + 0.015, name, ha="center", va="center", fontsize=11, weight="bold")
    ax.text(x, y - 0.03, note, ha="center", va="center", fontsize=7.5, color="#333333")


def arrow(ax, start, end, label, label_xy, rad=0.0, color=BLUE, style="-", width=1.4) -> None:
    ax.add_patch(FancyArrowPatch(start, end, connectionstyle=f"arc3,rad={rad}", arrowstyle="-|>", mutation_scale=14,
                                 lw=width, color=color, linestyle=style))
    if label:
        ax.text(*label_xy, label, ha="center", va="center", fontsize=8.5, color=color)


def main(out: Path = Path("docs/graph.png")) -> Path:
    """Draw the graph into ``out``."""
    fig, ax = plt.subplots(figsize=(10, 5.0))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.axis("off")
    for name, xy in NODES.items():
        box(ax, name, xy, NOTES[name])
    arrow(ax, (0.23, 0.68), (0.40, 0.68), "/reference", (0.315, 0.71))
    arrow(ax, (0.80, 0.745), (0.57, 0.745), "/joint_states (q, q_dot, delivered torque)", (0.685, 0.86), rad=0.35)
    arrow(ax, (0.57, 0.615), (0.80, 0.615), "/joint_commands (torque, the state's stamp)", (0.685, 0.50), rad=0.35)
    ax.text(0.9, 0.555, "owns /clock:\nsim time for every node", ha="center", fontsize=8, color=BLUE,
            style="italic")
    ax.plot([0.1, 0.9], [0.36, 0.36], color=GREY, lw=1, linestyle="--")
    for x, _ in (NODES["/trajectory"], NODES["/controller"], NODES["/plant"]):
        ax.plot([x, x], [0.62, 0.36], color=GREY, lw=0.8, linestyle="--")
    for name in ("/recorder", "/foxglove"):
        x, y = NODES[name]
        arrow(ax, (x, 0.36), (x, y + 0.06), "", (0, 0), color=GREY, style="--", width=0.8)
    ax.text(0.5, 0.39, "every topic of the run: /fault_status, /controller/* signals, /parameter_events, /tf, ...",
            ha="center", fontsize=8, color="#555555")
    ax.text(0.5, 0.96, "A run's ROS 2 graph: one process per node (ftc-ros experiment starts them; or ros2 run)",
            ha="center", fontsize=10)
    ax.text(0.5, 0.03, "lockstep: one control period per answered state, so a run over ROS equals "
            "ftc-ros simulate bit for bit", ha="center", fontsize=8, style="italic")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


if __name__ == "__main__":
    print(main())
