"""Shared fixtures: the packaged arm and the paper's scenario."""

import pytest

from ftc_ros.model import RobotModel
from ftc_ros.resources import default_urdf


@pytest.fixture(scope="session")
def arm() -> RobotModel:
    return RobotModel(default_urdf())
