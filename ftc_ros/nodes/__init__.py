"""Thin rclpy adapters over the core: parameters and messages in, a core call, messages out.

:data:`NODES` maps each executable to its module, for the graph runner (``cli/graph.py``) and the
tests; ``setup.py`` declares the same names for the console scripts and the ``lib/ftc_ros/``
launchers (``test_install.py`` checks that the two agree).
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
