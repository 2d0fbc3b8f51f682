"""ftc_ros: fault-tolerant synchronous TSMC with a Chebyshev neural network (paper reproduction).

The ROS-free core, in layers (each imports only from those above it in this list):

- :mod:`ftc_ros.wire`: stamps, strict JSON, message contents and CDR without ROS, the run's topics;
- :mod:`ftc_ros.arm`: the arm and its world (Pinocchio model, RK4 plant, faults, uncertainty,
  encoders, the reference of Eq. 45, forward kinematics, packaged data);
- :mod:`ftc_ros.laws`: the control laws and their parts (synchronisation, Chebyshev network,
  observer, fault detection, the switch between laws, the plugin registry);
- :mod:`ftc_ros.params`: every node's parameters, one declarative schema;
- :mod:`ftc_ros.run`: a run (scenario, the plant's and the controller's run, events, the link,
  the simulator, the executor, the core benchmark);
- :mod:`ftc_ros.results`: metrics, ensembles, the paper's numbers, tables, report, figures and
  provenance;
- :mod:`ftc_ros.bag`: MCAP bags (rosbag2 layout); :mod:`ftc_ros.studies`: study files, their
  runner and tuning.

On top: :mod:`ftc_ros.nodes` (the rclpy nodes, thin adapters) and :mod:`ftc_ros.cli` (``ftc-ros``).
Modules moved from the flat layout of 0.1 are still importable by their old names
(:mod:`ftc_ros._moved`).
"""

from . import _moved

__version__ = "0.1.0"

_moved.install()
