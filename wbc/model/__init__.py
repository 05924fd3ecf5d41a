"""Pinocchio model of a robot and its scene objects, with a per-step cache."""

from wbc.model.resources import example_robot_data_share, icub_urdf
from wbc.model.robot_model import RobotModel
from wbc.model.scene_objects import FixedBody, FloatingBody, PrismaticBody, RevoluteBody, SceneObject

__all__ = [
    "FixedBody",
    "FloatingBody",
    "PrismaticBody",
    "RevoluteBody",
    "RobotModel",
    "SceneObject",
    "example_robot_data_share",
    "icub_urdf",
]
