"""Whole-body dynamic control of humanoid robots by linear quadratic programs.

After J. Salini's thesis (2012): a time-stepping contact simulator with the
semantics of Arboris-python and an LQP-based whole-body controller, on Pinocchio.
"""

from importlib.metadata import PackageNotFoundError, version

from wbc.exceptions import (
    ConfigError,
    DimensionError,
    NonFiniteError,
    ResourceNotFound,
    UnknownNameError,
    UnsupportedPairError,
    WbcError,
)

try:
    __version__ = version("wbc")
except PackageNotFoundError:  # source tree without installation
    __version__ = "0.0.0"

__all__ = [
    "ConfigError",
    "DimensionError",
    "NonFiniteError",
    "ResourceNotFound",
    "UnknownNameError",
    "UnsupportedPairError",
    "WbcError",
    "__version__",
]
