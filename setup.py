"""ament_python package ftc_ros (colcon build, or pip install into a venv with the ros-jazzy wheels)."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "ftc_ros"
NODES = ["plant_node", "controller_node", "trajectory_node", "recorder_node"]

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/urdf", glob("urdf/*.urdf")),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        # `ros2 run` looks in <prefix>/lib/<pkg>/; a wheel ignores setup.cfg's
        # install_scripts, so the node launchers travel as data files (see conventions.md).
        (f"lib/{PACKAGE}", [f"ftc_ros/entry/{name}" for name in NODES]),
    ],
    # On a ROS 2 install these come from rosdep (package.xml); in a plain venv, from the extras.
    install_requires=["setuptools"],
    extras_require={
        "sim": ["numpy", "pin", "pyyaml", "mcap", "mcap-ros2-support", "matplotlib"],
        "ros-wheels": ["ros-jazzy-rclpy[fastrtps]", "ros-jazzy-common-interfaces", "ros-jazzy-rosgraph-msgs"],
        "test": ["pytest", "ruff", "wheel", "rosbags", "hypothesis"],
    },
    zip_safe=False,
    maintainer="ftc_ros developers",
    maintainer_email="ftc-ros@example.com",
    description="Fault-tolerant synchronous TSMC with a Chebyshev neural network, on ROS 2",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [f"{name} = {PACKAGE}.nodes.{name}:main" for name in NODES]
        + ["ftc-ros = ftc_ros.cli:main"],
    },
)
