"""ftc_ros: fault-tolerant synchronous TSMC with a Chebyshev neural network (paper reproduction).

The modules directly in this package are the ROS-free core (model, faults, trajectories, laws,
simulator, metrics). ROS adapters live in :mod:`ftc_ros.nodes`, bag I/O in :mod:`ftc_ros.bag`.
"""

__version__ = "0.1.0"
