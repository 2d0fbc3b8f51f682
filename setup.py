"""ament_python package ftc_ros (colcon build, or pip install into a venv with the ros-jazzy wheels)."""

import importlib.util
from glob import glob
from pathlib import Path

from setuptools import find_packages, setup
from setuptools.command.build_py import build_py


class BuildPyWithNativeStep(build_py):
    """Also compile the plant's RK4 step (ftc_ros/native/plant_step.cpp) where Pinocchio's C++
    headers are found (colcon build on a ROS install, a wheel built beside the pin wheel); where
    they are not, the plant integrates in numpy and this says so."""

    def run(self):
        super().run()
        spec = importlib.util.spec_from_file_location("ftc_native_build", Path("ftc_ros/native/build.py"))
        builder = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(builder)
        try:
            builder.build(Path(self.build_lib) / PACKAGE / "native")
        except RuntimeError as exc:
            print(f"ftc_ros: compiled plant step not built ({exc}); the plant integrates in numpy")

PACKAGE = "ftc_ros"
# The package's executables, declared here for colcon, pip and `ros2 run` (test_install.py checks that
# ftc_ros.nodes.NODES, which the graph runner starts, names the same ones).
NODES = ["plant_node", "controller_node", "trajectory_node", "recorder_node", "foxglove_node", "link_node"]
missing = [n for n in NODES if not Path(__file__).with_name(PACKAGE).joinpath("entry", n).is_file()]
if missing:
    raise SystemExit(f"setup.py: no launcher ftc_ros/entry/<name> for {missing}")

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/urdf", glob("urdf/*.urdf")),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        (f"share/{PACKAGE}/foxglove", glob("foxglove/*.json")),
        (f"share/{PACKAGE}/benchmark/suite-v1", glob("benchmark/suite-v1/*.yaml")),
        (f"share/{PACKAGE}/benchmark/suite-v2", glob("benchmark/suite-v2/*.yaml")),
        (f"share/{PACKAGE}/benchmark/suite-v3", glob("benchmark/suite-v3/*.yaml")),
        *[(f"share/{PACKAGE}/{d.rstrip('/')}", glob(f"{d}/*.yaml"))   # training suites (per robot), tuned sets
          for d in sorted(glob("benchmark/suite-v3/training") + glob("benchmark/suite-v3/training/*/")
                          + glob("benchmark/suite-v3/tuned/*/"))],
        # `ros2 run` looks in <prefix>/lib/<pkg>/; a wheel ignores setup.cfg's
        # install_scripts, so the node launchers travel as data files (see conventions.md).
        (f"lib/{PACKAGE}", [f"ftc_ros/entry/{name}" for name in NODES]),
    ],
    # On a ROS 2 install these come from rosdep (package.xml); in a plain venv, from the extras.
    install_requires=["setuptools"],
    extras_require={
        "sim": ["numpy", "pin", "pyyaml", "mcap", "mcap-ros2-support", "matplotlib"],
        "ros-wheels": ["ros-jazzy-rclpy[fastrtps]", "ros-jazzy-common-interfaces", "ros-jazzy-rosgraph-msgs",
                   "ros-jazzy-domain-coordinator"],
        "test": ["pytest", "pytest-xdist", "py-spy", "ruff", "wheel", "rosbags", "hypothesis", "websockets"],
        # the live view (foxglove_node): a server of Foxglove's WebSocket protocol on websockets
        "live": ["websockets"],
        # studies: Dask clusters, Optuna tuning, Parquet tables, another robot, progress bars, the benchmark's paired tests
        "studies": ["dask[distributed]", "optuna", "pyarrow", "example-robot-data", "tqdm", "scipy"],
        # Eigen's headers for the compiled plant step (ftc_ros/native); pin brings Pinocchio's
        "native": ["cmeel-eigen"],
        # the plant's second engine (plant_node -p engine:=mujoco, --engine mujoco)
        "mujoco": ["mujoco>=4"],
    },
    zip_safe=False,
    cmdclass={"build_py": BuildPyWithNativeStep},
    package_data={PACKAGE: ["native/plant_step.cpp", "native/serial_lanes.cpp", "native/serial_aba.hpp"]},
    maintainer="ftc_ros developers",
    maintainer_email="ftc-ros@example.com",
    description="Fault-tolerant synchronous TSMC with a Chebyshev neural network, on ROS 2",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [f"{name} = {PACKAGE}.nodes.{name}:main" for name in NODES]
        + ["ftc-ros = ftc_ros.cli:main"],
        # the built-in laws, registered as a plugin package registers its own (docs/extending.md)
        "ftc_ros.laws": [
            "ftsmc = ftc_ros.laws.ftsmc:Ftsmc",
            "aftc_stsmc = ftc_ros.laws.aftc_stsmc:AftcStsmc",
            "pftc_stsmc = ftc_ros.laws.pftc_stsmc:PftcStsmc",
            "nn_stsmc = ftc_ros.laws.nn_stsmc:NnStsmc",
            "computed_torque = ftc_ros.laws.computed_torque:ComputedTorque",
            "pd_gravity = ftc_ros.laws.pd_gravity:PdGravity",
            "super_twisting = ftc_ros.laws.super_twisting:SuperTwisting",
            "ndob_ct = ftc_ros.laws.ndob_ct:NdobComputedTorque",
            "aftc_stsmc_aw = ftc_ros.laws.aftc_stsmc:AftcStsmcAntiWindup",
            "nn_stsmc_robust = ftc_ros.laws.nn_stsmc:NnStsmcRobust",
        ],
    },
)
