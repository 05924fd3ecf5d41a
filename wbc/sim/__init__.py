"""Time-stepping contact simulator with the semantics of Arboris-python, on Pinocchio."""

from wbc.model.shapes import Box, Cylinder, Plane, Point, Shape, Sphere
from wbc.sim.ball_and_socket import BallAndSocketConstraint
from wbc.sim.constraint import Constraint
from wbc.sim.controllers import Controller, JointPDController, TorqueController, WeightController
from wbc.sim.gauss_seidel import ConstraintSolution, GaussSeidel
from wbc.sim.hdf5_logger import Hdf5Logger
from wbc.sim.joint_limits import JointLimits
from wbc.sim.observers import EnergyMonitor, Observer, PerfMonitor
from wbc.sim.soft_finger_contact import SoftFingerContact
from wbc.sim.world import World, simulate
from wbc.sim.zmp_monitor import ZMPMonitor, measured_zmp

__all__ = [
    "BallAndSocketConstraint",
    "Box",
    "Constraint",
    "ConstraintSolution",
    "Controller",
    "Cylinder",
    "EnergyMonitor",
    "GaussSeidel",
    "Hdf5Logger",
    "JointLimits",
    "JointPDController",
    "Observer",
    "PerfMonitor",
    "Plane",
    "Point",
    "Shape",
    "SoftFingerContact",
    "Sphere",
    "TorqueController",
    "WeightController",
    "World",
    "ZMPMonitor",
    "measured_zmp",
    "simulate",
]
