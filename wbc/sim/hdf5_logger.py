"""Record a simulation in an HDF5 file, for analysis and for replay in a 3D viewer.

Layout (T = number of states = len(timeline) for a complete run; row 0 is the
initial state, row i the state at ``timeline[i]``; a force in row i is the one
applied during the step that ended there, zero in row 0):

    /                         attrs: format = "wbc.sim/1", nq, nv, na,
                                     joint_names, actuated_joint_names (JSON lists),
                                     urdf_path ("" if none), gravity (3,)
    /timeline                 (T,)        time [s]
    /q                        (T, nq)     configuration (Pinocchio order; free flyer xyz + quaternion xyzw)
    /v                        (T, nv)     generalized velocity
    /gforce                   (T, nv)     Σ_c (τ_c0 + Z_c q̇(t+dt)): force applied by the controllers
    /constraint_gforce        (T, nv)     J̄ᵀ w̄: force applied by the constraints
    /controllers/<name>/gforce (T, nv)    τ_c0 returned by the controller
    /controllers/<name>/tau   (T, na)     torque of a TorqueController (actuated joints order)
    /constraints/<name>/active (T,)       bool, activity in the step
    /constraints/<name>/<quantity>        what ``Constraint.recorded()`` gives, e.g.
                                          force (T, k); for a SoftFingerContact: force (T, 3)
                                          world force of shape b on shape a, torsional_moment (T,),
                                          point (T, 3), distance (T,)
    /frames/<frame>           (T, 7)      world pose [x y z qx qy qz qw] of each recorded frame
    /shapes/<shape>           attrs: kind (Point, Sphere, Plane, Box, Cylinder), frame and the
                                     shape's parameters (radius, normal, offset, half_extents, length)
    /energy/kinetic, /energy/potential, /energy/total   (T,) [J]
    /gauss_seidel/iterations (T,) int, /gauss_seidel/residual (T,)

The frames recorded are ``frames`` plus those of the world's shapes (not the world
frame): with q and the model's URDF a viewer can draw every link, and the frames give
the objects and shapes directly. Data are kept in memory and written by ``finish()``.

Other packages add their own series with :meth:`Hdf5Logger.add_channel` (sampled at
every row, the initial one included), static datasets with :meth:`Hdf5Logger.add_dataset`,
and attributes through :attr:`Hdf5Logger.attrs` and :attr:`Hdf5Logger.group_attrs`;
during a run, :attr:`Hdf5Logger.series` holds the arrays, filled up to
:attr:`Hdf5Logger.rows` (a live viewer reads them).
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import h5py
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from wbc.exceptions import ConfigError
from wbc.model.shapes import WORLD_FRAME
from wbc.sim.controllers import TorqueController

if TYPE_CHECKING:
    from wbc.sim.world import World

FORMAT = "wbc.sim/1"


class Hdf5Logger:
    """Write the simulation to ``path`` (layout in the module docstring).

    Args:
        path: HDF5 file, overwritten.
        frames: model frames whose world poses are recorded (besides the shapes' frames).
        name: observer name.
    """

    def __init__(self, path: str | Path, frames: Sequence[str] = (), *, name: str = "hdf5") -> None:
        self.path = Path(path)
        self.frames = tuple(frames)
        self.name = name
        #: Root attributes written by :meth:`finish` besides the layout's own.
        self.attrs: dict[str, object] = {}
        #: {group path: {attribute: value}} written by :meth:`finish`.
        self.group_attrs: dict[str, dict[str, object]] = {}
        self._channels: dict[str, tuple[Callable[[], ArrayLike], tuple[int, ...], type]] = {}
        self._datasets: dict[str, np.ndarray] = {}
        self._dataset_attrs: dict[str, dict[str, object]] = {}
        self._series: dict[str, np.ndarray] = {}
        self._rows = 0

    def add_channel(self, key: str, sample: Callable[[], ArrayLike], shape: tuple[int, ...] = (),
                    dtype: type = float) -> None:
        """Record ``sample()`` (an array of ``shape``) at every row as dataset ``key``.

        Must be called before the simulation starts (before :meth:`init`).
        """
        if key in self._channels:
            raise ConfigError(f"{self.name}: channel {key!r} is already recorded")
        self._channels[key] = (sample, tuple(shape), dtype)

    def add_dataset(self, key: str, data: ArrayLike,
                    attrs: Mapping[str, object] | None = None) -> None:
        """Write ``data`` as dataset ``key`` (with ``attrs``) at :meth:`finish` (static, not per row)."""
        self._datasets[key] = np.asarray(data)
        self._dataset_attrs[key] = dict(attrs or {})

    @property
    def series(self) -> Mapping[str, np.ndarray]:
        """{dataset key: preallocated (T, ...) array}, rows filled up to :attr:`rows`."""
        return self._series

    @property
    def rows(self) -> int:
        """Number of rows recorded so far."""
        return self._rows

    def init(self, world: World, timeline: np.ndarray) -> None:
        self._world = world
        model = world.model
        for frame in self.frames:
            model.frame_id(frame)
        shape_frames = [s.frame for s in world.shapes.values() if s.frame != WORLD_FRAME]
        self._frames = tuple(dict.fromkeys((*self.frames, *shape_frames)))
        rows = len(timeline)
        self._rows = 0
        self._series: dict[str, np.ndarray] = {
            "timeline": np.zeros(rows),
            "q": np.zeros((rows, model.nq)),
            "v": np.zeros((rows, model.nv)),
            "gforce": np.zeros((rows, model.nv)),
            "constraint_gforce": np.zeros((rows, model.nv)),
            "energy/kinetic": np.zeros(rows),
            "energy/potential": np.zeros(rows),
            "energy/total": np.zeros(rows),
            "gauss_seidel/iterations": np.zeros(rows, dtype=int),
            "gauss_seidel/residual": np.zeros(rows),
        }
        for name in world.controller_gforces:
            self._series[f"controllers/{name}/gforce"] = np.zeros((rows, model.nv))
        self._torque_controllers = {
            c.name: c for c in world.controllers if isinstance(c, TorqueController)
        }
        for name in self._torque_controllers:
            self._series[f"controllers/{name}/tau"] = np.zeros((rows, model.na))
        for constraint in world.constraints:
            self._series[f"constraints/{constraint.name}/active"] = np.zeros(rows, dtype=bool)
            for quantity, value in constraint.recorded().items():
                self._series[f"constraints/{constraint.name}/{quantity}"] = np.zeros(
                    (rows, *np.shape(value))
                )
        for frame in self._frames:
            self._series[f"frames/{frame}"] = np.zeros((rows, 7))
        for key, (_, shape, dtype) in self._channels.items():
            if key in self._series:
                raise ConfigError(f"{self.name}: channel {key!r} collides with the layout's dataset")
            self._series[key] = np.zeros((rows, *shape), dtype=dtype)
        self._record(initial=True)

    def _record(self, initial: bool = False) -> None:
        world, row, series = self._world, self._rows, self._series
        if row >= len(series["timeline"]):
            return
        model = world.model
        model.update(world.q, world.v)
        series["timeline"][row] = world.t
        series["q"][row] = world.q
        series["v"][row] = world.v
        kinetic, potential = model.kinetic_energy, model.potential_energy
        series["energy/kinetic"][row] = kinetic
        series["energy/potential"][row] = potential
        series["energy/total"][row] = kinetic + potential
        for frame in self._frames:
            series[f"frames/{frame}"][row] = pin.SE3ToXYZQUAT(model.frame_placement(frame))
        for key, (sample, _, _) in self._channels.items():
            series[key][row] = sample()
        if not initial:
            series["gforce"][row] = world.applied_gforce
            series["constraint_gforce"][row] = world.constraint_gforce
            series["gauss_seidel/iterations"][row] = world.gs_iterations
            series["gauss_seidel/residual"][row] = world.gs_residual
            for name, gforce in world.controller_gforces.items():
                series[f"controllers/{name}/gforce"][row] = gforce
            for name, controller in self._torque_controllers.items():
                series[f"controllers/{name}/tau"][row] = controller.tau
            for constraint in world.constraints:
                prefix = f"constraints/{constraint.name}/"
                series[prefix + "active"][row] = constraint.is_active()
                for quantity, value in constraint.recorded().items():
                    series[prefix + quantity][row] = value
        self._rows += 1

    def update(self, dt: float) -> None:
        self._record()

    def finish(self) -> None:
        """Write the recorded rows to the file."""
        world, model = self._world, self._world.model
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with h5py.File(self.path, "w") as file:
            file.attrs["format"] = FORMAT
            file.attrs["nq"], file.attrs["nv"], file.attrs["na"] = model.nq, model.nv, model.na
            file.attrs["joint_names"] = json.dumps(list(model.joint_names))
            file.attrs["actuated_joint_names"] = json.dumps(list(model.actuated_joint_names))
            file.attrs["urdf_path"] = str(model.urdf_path or "")
            file.attrs["gravity"] = np.asarray(model.model.gravity.linear)
            for key, value in self.attrs.items():
                file.attrs[key] = value
            for key, values in self._series.items():
                file.create_dataset(key, data=values[: self._rows])
            for key, data in self._datasets.items():
                dataset = file.create_dataset(key, data=data)
                for name, value in self._dataset_attrs[key].items():
                    dataset.attrs[name] = value
            for shape in world.shapes.values():
                group = file.require_group(f"shapes/{shape.name}")
                group.attrs["kind"] = type(shape).__name__
                for field in dataclasses.fields(shape):
                    if field.name != "name":
                        group.attrs[field.name] = getattr(shape, field.name)
            for path, attributes in self.group_attrs.items():
                group = file.require_group(path)
                for key, value in attributes.items():
                    group.attrs[key] = value
