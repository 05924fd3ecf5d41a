"""The solver benchmark's scripts (``benchmarks/solvers/``, not a package) and its test set."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

SCRIPTS = Path(__file__).resolve().parents[2] / "benchmarks" / "solvers"
if str(SCRIPTS) not in sys.path:
    sys.path.insert(0, str(SCRIPTS))

from qp_set import QPSetFile, read_test_set  # noqa: E402
from record import DEFAULT_OUTPUT  # noqa: E402


@pytest.fixture(scope="session")
def test_set() -> QPSetFile:
    """The committed test set ``benchmarks/data/wbc_qps_v1.h5``."""
    return read_test_set(DEFAULT_OUTPUT)
