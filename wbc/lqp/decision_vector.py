"""The dynamic variable X = [q̈, χ], χ = [w_c, τ] of the LQP (§2.1.1), by name.

One object owns the layout: q̈ [nv], then the wrench of every contact and closure
in the order given (3 entries for a point contact, 3 or 6 for a closure), then the
actuator torques τ [na] in ``model.actuated_joint_names`` order. The layout is fixed
for the life of a controller: an open contact keeps its columns (its force is then
bounded to zero), so matrices keep their shapes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Protocol

import numpy as np

from wbc.exceptions import ConfigError, DimensionError, UnknownNameError

if TYPE_CHECKING:
    from wbc.model import RobotModel


class WrenchSource(Protocol):
    """A contact or closure: a named wrench acting through a Jacobian."""

    name: str

    @property
    def wrench_size(self) -> int:
        """Number of wrench entries (3 or 6)."""

    def jacobian(self, model: RobotModel) -> np.ndarray:
        """J [k × nv]: the wrench's generalized force is Jᵀ w."""


class DecisionVector:
    """Slices of X = [q̈, w_c, τ] and the generalized force map J_χᵀ = [J_cᵀ Sᵀ] (Eq. 2.1).

    Args:
        model: the robot model.
        wrenches: contacts and closures, in the order of their columns in χ.
    """

    def __init__(self, model: RobotModel, wrenches: Sequence[WrenchSource] = ()) -> None:
        self.model = model
        self.nv, self.na = model.nv, model.na
        self._sources: dict[str, WrenchSource] = {}
        self._slices: dict[str, slice] = {}
        offset = self.nv
        for source in wrenches:
            if source.name in self._sources:
                raise ConfigError(f"two contacts or closures are named {source.name!r}")
            width = int(source.wrench_size)
            self._sources[source.name] = source
            self._slices[source.name] = slice(offset, offset + width)
            offset += width
        self.n_wrench = offset - self.nv
        self._acceleration = slice(0, self.nv)
        self._torque = slice(offset, offset + self.na)
        self._action = slice(self.nv, offset + self.na)
        self._size = offset + self.na
        self._wrench_map = np.zeros((self.nv, self.n_action))
        self._wrench_map[:, self.n_wrench:] = model.selection.T
        self._action_columns = [(source, self.action_wrench(name))
                                for name, source in self._sources.items()]

    # --- sizes and slices ----------------------------------------------------------------

    @property
    def size(self) -> int:
        """Number of entries of X: nv + Σ wrench sizes + na."""
        return self._size

    @property
    def n_action(self) -> int:
        """Number of entries of χ = [w_c, τ]."""
        return self._size - self.nv

    @property
    def acceleration(self) -> slice:
        """Columns of q̈ in X."""
        return self._acceleration

    @property
    def action(self) -> slice:
        """Columns of χ = [w_c, τ] in X."""
        return self._action

    @property
    def torque(self) -> slice:
        """Columns of τ in X."""
        return self._torque

    @property
    def wrench_names(self) -> tuple[str, ...]:
        """Contacts and closures, in column order."""
        return tuple(self._sources)

    def wrench(self, name: str) -> slice:
        """Columns of the wrench of contact or closure ``name`` in X."""
        try:
            return self._slices[name]
        except KeyError:
            raise UnknownNameError("contact or closure", name, self._sources) from None

    def action_wrench(self, name: str) -> slice:
        """Columns of the wrench of contact or closure ``name`` in χ = [w_c, τ]."""
        columns = self.wrench(name)
        return slice(columns.start - self.nv, columns.stop - self.nv)

    def source(self, name: str) -> WrenchSource:
        self.wrench(name)
        return self._sources[name]

    def wrench_jacobian(self, name: str) -> np.ndarray:
        """J_w [k × nv] of contact or closure ``name`` at the model's last update."""
        self.wrench(name)
        return self._sources[name].jacobian(self.model)

    # --- maps ----------------------------------------------------------------------------

    def wrench_map(self) -> np.ndarray:
        """J_χᵀ = [J_cᵀ Sᵀ] [nv × n_action] at the model's last update (Eq. 2.1).

        The returned array is reused at the next call.
        """
        for source, columns in self._action_columns:
            self._wrench_map[:, columns] = source.jacobian(self.model).T
        return self._wrench_map

    def split(self, x: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray], np.ndarray]:
        """(q̈ [nv], {contact or closure: wrench}, τ [na]) from X (copies)."""
        x = np.asarray(x, dtype=float)
        if x.shape != (self.size,):
            raise DimensionError(f"X must have shape ({self.size},), got {x.shape}")
        wrenches = {name: x[columns].copy() for name, columns in self._slices.items()}
        return x[self._acceleration].copy(), wrenches, x[self._torque].copy()

    def __repr__(self) -> str:
        parts = [f"ddq[{self.nv}]"] + [
            f"{n}[{s.stop - s.start}]" for n, s in self._slices.items()
        ] + [f"tau[{self.na}]"]
        return f"DecisionVector({', '.join(parts)}; size {self.size})"
