"""ftc_ros: fault-tolerant synchronous TSMC with a Chebyshev neural network (paper reproduction).

The ROS-free core, in layers (each imports only from those above it in this list; test_layers.py
checks it from the files, imports inside functions included):

- :mod:`ftc_ros.rules`: the vocabulary of parameters (a rule, a declared parameter, the refusals);
- :mod:`ftc_ros.wire`: stamps, strict JSON and YAML, message contents and CDR without ROS, the
  ``.msg`` definitions, the run's topics, the live view's protocol;
- :mod:`ftc_ros.native`: the compiled plant step;
- :mod:`ftc_ros.arm`: the arm and its world (Pinocchio model, RK4 plant, faults, uncertainty,
  encoders, the reference of Eq. 45, forward kinematics and /tf, packaged data);
- :mod:`ftc_ros.laws`: the control laws and their parts (synchronisation, Chebyshev network,
  observer, fault detection, the switch between laws, the plugin registry);
- :mod:`ftc_ros.params`: every node's parameters (one declarative schema), parameter files, the
  core objects parameters describe, the paper's scenario;
- :mod:`ftc_ros.run`: a run (scenario, the plant's and the controller's run, events, the link,
  the simulator, the run as a record with its metrics, the executor, the core benchmark);
- :mod:`ftc_ros.results`: ensembles, tables, report, figures and provenance;
- :mod:`ftc_ros.bag`: MCAP bags (rosbag2 layout); :mod:`ftc_ros.studies`: study files, their
  runner, the benchmark and tuning.

On top: :mod:`ftc_ros.nodes` (the rclpy nodes, thin adapters) and :mod:`ftc_ros.cli` (``ftc-ros``).
"""

__version__ = "0.1.0"
