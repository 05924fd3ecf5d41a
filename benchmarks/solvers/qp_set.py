"""The solver test set file: QPs recorded from closed-loop runs, versioned HDF5 (format v1).

Layout of ``wbc_qps_v1.h5``::

    /                      attrs: format = "wbc.qps", version = 1, wbc_version, date (UTC,
                           ISO 8601), generator (the command that wrote it), configs (JSON),
                           reference_backend, count
    /problems/<id>/        one QP  min ½ xᵀPx + qᵀx  s.t.  G x ≤ h,  A x = b,  lb ≤ x ≤ ub
        attrs              scenario, step, time [s], formalism, strategy, level, stage,
                           tolerance (ε the controller gave the backend)
        P, G, A            a dense (m, n) dataset, or a CSR group {data, indices, indptr}
                           with attr shape, whichever is smaller
        q, h, b, lb, ub    vectors (absent when the QP has none)
        reference/         x, and the multipliers y, z, z_box of the reference solution;
                           attr backend: the backend that found it

Every dataset is gzip-compressed and carries no timestamp, so that the same QPs give the
same bytes but for the root's ``date``. Readers get dense numpy arrays: the backends were
given dense matrices.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np
import qpsolvers
import scipy.sparse as sp

FORMAT = "wbc.qps"
VERSION = 1
MATRICES = ("P", "G", "A")
VECTORS = ("q", "h", "b", "lb", "ub")
MULTIPLIERS = ("x", "y", "z", "z_box")
LABELS = ("scenario", "step", "time", "formalism", "strategy", "level", "stage", "tolerance")


@dataclass(frozen=True, eq=False)
class RecordedQP:
    """One QP of the test set, with where it came from and the reference solution.

    Attributes:
        name: identifier in the file (``p0000``, ...).
        problem: the QP as the backend received it (dense arrays).
        scenario: name of the experiment config.
        step: control step index of the run (0 = first step).
        time: simulated time of that step [s].
        formalism: ``full`` or ``action``.
        strategy: ``weighted`` or ``hierarchical``.
        level: priority level of the QP (0 for the weighted strategy).
        stage: 1 (whole QP) or 2 (refinement of the flat directions) of the two-stage solve.
        tolerance: ε the controller gave the backend for this QP.
        reference: {"x", "y", "z", "z_box"} of the reference solution (absent keys: none).
        reference_backend: the backend that found it.
    """

    name: str
    problem: qpsolvers.Problem
    scenario: str
    step: int
    time: float
    formalism: str
    strategy: str
    level: int
    stage: int
    tolerance: float
    reference: Mapping[str, np.ndarray] = field(default_factory=dict)
    reference_backend: str = ""

    @property
    def size(self) -> tuple[int, int, int]:
        """(variables, inequality rows, equality rows)."""
        p = self.problem
        return (p.q.size, 0 if p.G is None else p.G.shape[0], 0 if p.A is None else p.A.shape[0])


@dataclass(frozen=True)
class QPSetFile:
    """The file's root attributes and its problems (in file order)."""

    attrs: Mapping[str, Any]
    problems: tuple[RecordedQP, ...]


def _dataset(group: h5py.Group, name: str, data: np.ndarray) -> None:
    data = np.asarray(data)
    options = dict(compression="gzip", compression_opts=9, shuffle=True) if data.size > 16 else {}
    group.create_dataset(name, data=data, track_times=False, **options)


def _write_matrix(group: h5py.Group, name: str, matrix: np.ndarray) -> None:
    """A dense dataset, or CSR when it takes less room (nnz · 12 B + indptr < m n · 8 B)."""
    matrix = np.asarray(matrix, dtype=float)
    csr = sp.csr_matrix(matrix)
    if csr.nnz * 12 + (matrix.shape[0] + 1) * 4 < matrix.size * 8:
        sub = group.create_group(name, track_order=True)
        sub.attrs["format"] = "csr"
        sub.attrs["shape"] = np.asarray(matrix.shape, dtype=np.int64)
        _dataset(sub, "data", csr.data)
        _dataset(sub, "indices", csr.indices.astype(np.int32))
        _dataset(sub, "indptr", csr.indptr.astype(np.int32))
    else:
        _dataset(group, name, matrix)


def _read_matrix(node: h5py.Dataset | h5py.Group) -> np.ndarray:
    if isinstance(node, h5py.Group):
        if node.attrs.get("format") != "csr":
            raise ValueError(f"{node.name}: a matrix group must be CSR, "
                             f"got {node.attrs.get('format')!r}")
        shape = tuple(int(s) for s in node.attrs["shape"])
        return sp.csr_matrix((node["data"][()], node["indices"][()], node["indptr"][()]),
                             shape=shape).toarray()
    return node[()]


def write_test_set(path: str | Path, problems: Iterable[RecordedQP],
                   attrs: Mapping[str, Any]) -> Path:
    """Write ``problems`` to ``path`` (layout in the module docstring); returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    problems = list(problems)
    with h5py.File(path, "w", track_order=True) as file:
        file.attrs["format"] = FORMAT
        file.attrs["version"] = VERSION
        for key, value in attrs.items():
            file.attrs[key] = json.dumps(value) if isinstance(value, list | tuple | dict) else value
        file.attrs["count"] = len(problems)
        root = file.create_group("problems", track_order=True)
        for record in problems:
            group = root.create_group(record.name, track_order=True)
            for label in LABELS:
                group.attrs[label] = getattr(record, label)
            for name in MATRICES:
                value = getattr(record.problem, name)
                if value is not None:
                    _write_matrix(group, name, value)
            for name in VECTORS:
                value = getattr(record.problem, name)
                if value is not None:
                    _dataset(group, name, np.asarray(value, dtype=float))
            reference = group.create_group("reference", track_order=True)
            reference.attrs["backend"] = record.reference_backend
            for name, value in record.reference.items():
                if value is not None:
                    _dataset(reference, name, np.asarray(value, dtype=float))
    return path


def _label(value: Any) -> Any:
    return value.item() if isinstance(value, np.generic) else value


def read_test_set(path: str | Path, names: Sequence[str] | None = None) -> QPSetFile:
    """The test set at ``path`` (all problems, or those of ``names``), as dense QPs.

    Raises:
        FileNotFoundError: no file at ``path``.
        ValueError: not a test set file of a version this reader knows.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no QP test set at {path}; record it with "
                                f"`python benchmarks/solvers/record.py`")
    with h5py.File(path, "r") as file:
        attrs = {key: _label(value) for key, value in file.attrs.items()}
        if attrs.get("format") != FORMAT or attrs.get("version") != VERSION:
            raise ValueError(f"{path}: expected format {FORMAT!r} version {VERSION}, got "
                             f"{attrs.get('format')!r} version {attrs.get('version')!r}")
        for key in ("configs", "runs"):
            if isinstance(attrs.get(key), str):
                attrs[key] = json.loads(attrs[key])
        groups = file["problems"]
        selected = list(groups) if names is None else list(names)
        problems = []
        for name in selected:
            group = groups[name]
            arrays = {m: _read_matrix(group[m]) for m in MATRICES if m in group}
            arrays.update({v: group[v][()] for v in VECTORS if v in group})
            problem = qpsolvers.Problem(**arrays)
            reference = {k: group["reference"][k][()] for k in MULTIPLIERS
                         if k in group["reference"]}
            labels = {label: _label(group.attrs[label]) for label in LABELS}
            problems.append(RecordedQP(name=name, problem=problem, reference=reference,
                                       reference_backend=str(group["reference"].attrs["backend"]),
                                       **labels))
    return QPSetFile(attrs=attrs, problems=tuple(problems))
