"""Variants of one experiment compared at identical states (lock-step runs).

Closed-loop runs of two controllers drift apart, and a torque difference between them
then mixes the controllers' difference with the trajectories'. Here the reference
experiment runs closed loop; after each of its steps every variant is put in the
reference's state (q, q̇; time advances alike), so each variant's controller computes
its torque on the very states the reference met. Used to compare formalisms (§3.5.1),
task-space representations (§3.5.2) and QP backends.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from wbc.config import parse_config
from wbc.scenarios.experiment import Experiment

#: (K_H, K_N) of the task-space dynamics representation (§2.3.3, §3.5.2): Λ and √Λ⁻¹.
TASK_SPACE = ("inertia", "inverse_inertia")


def variant(path: str | Path, *, formalism: str | None = None, backend: str | None = None,
            tolerance: float | None = None, task_space: bool = False,
            duration: float | None = None, overrides: Mapping[str, Any] | None = None) -> Experiment:
    """The experiment file ``path`` with another formalism, backend, tolerance, duration, or
    every task (walking's too) in the task-space dynamics representation (K_H = Λ,
    K_N = √Λ⁻¹)."""
    path = Path(path)
    document = yaml.safe_load(path.read_text())
    controller = document.setdefault("controller", {})
    for key, value in (("formalism", formalism), ("backend", backend), ("tolerance", tolerance)):
        if value is not None:
            controller[key] = value
    if duration is not None:
        document["duration"] = duration
    if task_space:
        homogenization, normalization = TASK_SPACE
        for task in document.get("tasks", []):
            if task.get("type") not in ("contact_force", "torque"):  # force tasks have no Λ
                task.update(homogenization=homogenization, normalization=normalization)
        if document.get("walking") is not None:
            document["walking"].update(homogenization=homogenization, normalization=normalization)
    document.update(overrides or {})
    return Experiment(parse_config(document, str(path)), base_dir=path.parent, source=str(path))


@dataclass
class StepRecord:
    """Per step of one experiment: torque [N·m] (na,), success, and the control step's parts [s]."""

    torque: list[np.ndarray] = field(default_factory=list)
    success: list[bool] = field(default_factory=list)
    update_time: list[float] = field(default_factory=list)
    build_time: list[float] = field(default_factory=list)
    solve_time: list[float] = field(default_factory=list)

    def add(self, experiment: Experiment) -> None:
        solution = experiment.controller.solution
        self.torque.append(solution.torque.copy())
        self.success.append(bool(solution.success))
        self.update_time.append(solution.update_time)
        self.build_time.append(solution.build_time)
        self.solve_time.append(solution.solve_time)

    @property
    def torques(self) -> np.ndarray:
        return np.array(self.torque)

    @property
    def failures(self) -> int:
        return int(len(self.success) - sum(self.success))


def relative_torque_difference(torques: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """‖τ − τ_ref‖ / ‖τ_ref‖ per step (steps, na) → (steps,)."""
    norms = np.linalg.norm(reference, axis=1)
    return np.linalg.norm(torques - reference, axis=1) / np.where(norms > 0.0, norms, 1.0)


def run_in_lockstep(reference: Experiment, variants: Mapping[str, Experiment],
                    steps: int | None = None) -> dict[str, StepRecord]:
    """Run ``reference`` closed loop and ``variants`` on its states; records per step.

    The variants must be built from the same scene (same model sizes and dt). Returns
    {"reference": …, name: …} of :class:`StepRecord`.
    """
    dt = reference.config.dt
    for name, variant in variants.items():
        if variant.config.dt != dt or variant.model.nq != reference.model.nq:
            raise ValueError(f"variant {name!r} is not a variant of the reference's scene")
    steps = int(round(reference.config.duration / dt)) if steps is None else steps
    records = {"reference": StepRecord(), **{name: StepRecord() for name in variants}}
    for _ in range(steps):
        reference.step()
        records["reference"].add(reference)
        for name, variant in variants.items():
            variant.step()
            records[name].add(variant)
            variant.world.q, variant.world.v = reference.world.q, reference.world.v
            variant.measurements.update()
    return records
