"""Shared fixtures: the packaged arm and the paper's scenario."""

import pytest

from ftc_ros.arm.model import RobotModel
from ftc_ros.arm.resources import default_urdf


@pytest.fixture(scope="session")
def arm() -> RobotModel:
    return RobotModel(default_urdf())


@pytest.fixture
def graph(tmp_path):
    """An isolated ROS graph (own ROS_DOMAIN_ID); its processes are stopped afterwards."""
    from rosgraph import Graph
    g = Graph(tmp_path)
    yield g
    g.close()
