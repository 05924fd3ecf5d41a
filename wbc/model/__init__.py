"""Pinocchio model of a robot and its scene objects, with a per-step cache."""

from wbc.model.resources import example_robot_data_share, icub_urdf
from wbc.model.robot_model import RobotModel
from wbc.model.scene_objects import FixedBody, FloatingBody, PrismaticBody, RevoluteBody, SceneObject
from wbc.model.shapes import (
    Box,
    Cylinder,
    Plane,
    Point,
    Proximity,
    Shape,
    Sphere,
    check_pair,
    is_supported_pair,
    model_shape_distance,
    point_jacobian,
    shape_distance,
    shape_pose,
)
from wbc.model.support import SupportPolygon, zmp_from_point_forces

__all__ = [
    "Box",
    "Cylinder",
    "FixedBody",
    "FloatingBody",
    "Plane",
    "Point",
    "PrismaticBody",
    "Proximity",
    "RevoluteBody",
    "RobotModel",
    "SceneObject",
    "Shape",
    "Sphere",
    "SupportPolygon",
    "check_pair",
    "example_robot_data_share",
    "icub_urdf",
    "is_supported_pair",
    "model_shape_distance",
    "point_jacobian",
    "shape_distance",
    "shape_pose",
    "zmp_from_point_forces",
]
