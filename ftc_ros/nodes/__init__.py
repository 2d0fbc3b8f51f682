"""Thin rclpy adapters over the core: parameters and messages in, a core call, messages out.

:data:`NODES` is the one list of the package's executables: ``setup.py`` (console scripts and
the ``lib/ftc_ros/`` launchers), the graph runner and the install test read it from here. This
module imports nothing, so that ``setup.py`` can read it without the package's dependencies.
"""

#: executable name -> module (``ros2 run ftc_ros <name>`` runs ``python -m <module>``)
NODES = {
    "plant_node": "ftc_ros.nodes.plant_node",
    "controller_node": "ftc_ros.nodes.controller_node",
    "trajectory_node": "ftc_ros.nodes.trajectory_node",
    "recorder_node": "ftc_ros.nodes.recorder_node",
    "foxglove_node": "ftc_ros.nodes.foxglove_node",
    "link_node": "ftc_ros.nodes.link_node",
}
