"""SolverSettings: backend choice, the tolerance mapping table, warm start, options."""

from __future__ import annotations

import math

import pytest
import qpsolvers

from wbc import UnknownNameError
from wbc.solvers import (
    SUPPORTED_BACKENDS,
    WARM_START_BACKENDS,
    QPError,
    SolverSettings,
    UnknownBackendError,
    available_backends,
)
from wbc.solvers.settings import RESIDUAL_MARGIN

# ε enters each backend's options under these names (the module's table)
MAPPED = {
    "clarabel": ("tol_gap_abs", "tol_gap_rel", "tol_feas"),
    "cvxopt": ("abstol", "reltol", "feastol"),
    "daqp": ("primal_tol",),
    "osqp": ("eps_abs", "eps_rel"),
    "piqp": ("eps_abs", "eps_rel", "eps_duality_gap_abs", "eps_duality_gap_rel"),
    "proxqp": ("eps_abs", "eps_rel", "eps_duality_gap_abs", "eps_duality_gap_rel"),
    "quadprog": (),
}
ITERATION_LIMIT = {"clarabel": "max_iter", "cvxopt": "maxiters", "daqp": "iter_limit",
                   "osqp": "max_iter", "piqp": "max_iter", "proxqp": "max_iter"}


def test_every_supported_backend_is_installed_here():
    assert available_backends() == sorted(SUPPORTED_BACKENDS)
    assert set(MAPPED) == set(SUPPORTED_BACKENDS)


def test_tolerance_is_mapped_onto_the_backend_options(backend):
    options = SolverSettings(backend, tolerance=3e-9).backend_options
    for name in MAPPED[backend]:
        assert options[name] == 3e-9, name
    if backend in ("proxqp", "piqp"):
        assert options["check_duality_gap"] is True
    if backend == "osqp":
        assert options["polishing"] is True
    if backend == "daqp":
        assert options["dual_tol"] == 1e-12 and options["eta_prox"] == pytest.approx(3e-11)
    if backend == "quadprog":
        assert dict(options) == {}


def test_max_iter_uses_the_backend_name_for_it(backend):
    if backend == "quadprog":
        with pytest.raises(QPError, match="quadprog has no iteration limit"):
            SolverSettings(backend, max_iter=10)
        return
    assert SolverSettings(backend, max_iter=17).backend_options[ITERATION_LIMIT[backend]] == 17
    assert ITERATION_LIMIT[backend] not in SolverSettings(backend).backend_options


def test_raw_options_pass_through_and_override_the_mapping():
    raw = {"eps_abs": 1e-5, "rho": 0.2}
    settings = SolverSettings("proxqp", tolerance=1e-9, options=raw)
    assert settings.backend_options["eps_abs"] == 1e-5
    assert settings.backend_options["eps_rel"] == 1e-9
    assert settings.backend_options["rho"] == 0.2
    raw["rho"] = 5.0  # the settings keep their own copy
    assert settings.options["rho"] == 0.2 and settings.backend_options["rho"] == 0.2


def test_unknown_backend_lists_the_installed_ones():
    with pytest.raises(UnknownBackendError) as info:
        SolverSettings("proxq")
    message = str(info.value)
    assert "did you mean 'proxqp'" in message
    for backend in available_backends():
        assert backend in message
    assert isinstance(info.value, QPError) and isinstance(info.value, UnknownNameError)


def test_supported_but_missing_backend_says_how_to_install_it(monkeypatch):
    installed = [backend for backend in qpsolvers.available_solvers if backend != "piqp"]
    monkeypatch.setattr(qpsolvers, "available_solvers", installed)
    with pytest.raises(UnknownBackendError, match=r"'piqp' is supported but not installed.*"
                                                  r"pip install qpsolvers\[piqp\]"):
        SolverSettings("piqp")


def test_installed_backend_without_a_tolerance_mapping_is_refused(monkeypatch):
    monkeypatch.setattr(qpsolvers, "available_solvers", [*qpsolvers.available_solvers, "scs"])
    with pytest.raises(UnknownBackendError, match="'scs' is installed but wbc does not know"):
        SolverSettings("scs")


@pytest.mark.parametrize("field, value", [("tolerance", 0.0), ("tolerance", -1e-8),
                                          ("tolerance", math.nan), ("tolerance", "tight"),
                                          ("max_iter", 0), ("max_iter", 2.5), ("max_iter", True),
                                          ("warm_start", 1), ("options", ["eps_abs"]),
                                          ("max_primal_residual", 0.0)])
def test_bad_settings_name_the_field(field, value):
    with pytest.raises(QPError, match=f"SolverSettings: {field}"):
        SolverSettings("daqp", **{field: value})


def test_warm_start_only_for_backends_that_use_an_initial_guess(backend):
    assert SolverSettings(backend).uses_warm_start == (backend in WARM_START_BACKENDS)
    assert not SolverSettings(backend, warm_start=False).uses_warm_start


def test_primal_threshold_is_relative_to_the_problem_scale():
    settings = SolverSettings("daqp", tolerance=1e-8)
    assert settings.primal_threshold(0.01) == pytest.approx(RESIDUAL_MARGIN * 1e-8)
    assert settings.primal_threshold(300.0) == pytest.approx(RESIDUAL_MARGIN * 1e-8 * 300.0)
    assert SolverSettings("daqp", max_primal_residual=1e-4).primal_threshold(300.0) == 1e-4
