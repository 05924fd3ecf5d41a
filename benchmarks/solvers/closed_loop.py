"""Each backend in the loop: the standing and walking experiments run end to end, then replayed.

For each config and backend b (tolerance ``wbc.solvers.FINEST_TOLERANCE``):

1. **Run**: ``Experiment.from_file(config, {"controller.backend": b, "controller.tolerance":
   ε_b}).run(...)``: its ``expect`` verdict, QP failures and control-step times (mean,
   median, p99 of ``metrics.json``), and the largest torque difference to the reference
   run along each backend's own trajectory (labelled *closed loop*: it mixes the backend's
   answer with the divergence of the trajectories).
2. **Replay**: the same experiment with backend b, its world set before every step to the
   state (q, q̇) the reference run logged at that step, so that every backend answers the
   same control problems: the largest torque difference to the reference torques
   ‖τ_b − τ_ref‖∞ over the steps [N·m], and the QP failures. Events fire on the replayed
   states as they did in the reference run. The reference backend replayed against
   itself gives exactly 0 (the controller is deterministic).

The reference run is the config's own high-accuracy backend: daqp at ε = 1e-10.
"""

from __future__ import annotations

import math
import tempfile
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from wbc.solvers import FINEST_TOLERANCE

REFERENCE_BACKEND = "daqp"
CONFIGS: tuple[str, ...] = ("standing", "walking")


@dataclass(frozen=True)
class ClosedLoopResult:
    """One backend driving one experiment (module docstring).

    Attributes:
        scenario: config name.
        backend: qpsolvers keyword.
        tolerance: ε given to the controller.
        passed: the run met its ``expect`` bounds with no failed QP and no error.
        qp_failures: failed QPs of the run.
        step_mean_us, step_median_us, step_p99_us: control-step times of the run [µs].
        replay_torque_error: max over steps of ‖τ_b − τ_ref‖∞ at the reference states [N·m].
        replay_failures: failed QPs of the replay.
        closed_loop_torque_error: max over steps of ‖τ_b(t) − τ_ref(t)‖∞ along the runs [N·m].
        reference_peak_torque: max over steps of ‖τ_ref‖∞ [N·m] (scale of the errors).
        error: why the run stopped early, None if it did not.
    """

    scenario: str
    backend: str
    tolerance: float
    passed: bool
    qp_failures: int
    step_mean_us: float
    step_median_us: float
    step_p99_us: float
    replay_torque_error: float
    replay_failures: int
    closed_loop_torque_error: float
    reference_peak_torque: float
    error: str | None


def _overrides(backend: str) -> dict:
    return {"controller.backend": backend, "controller.tolerance": FINEST_TOLERANCE[backend]}


def _logged_run(log: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q [(T, nq)], v [(T, nv)], τ [(T, na)]) of a run log; row i + 1 holds the torque
    of the step that started at row i."""
    with h5py.File(log, "r") as file:
        return file["q"][()], file["v"][()], file["control/tau"][()]


def replay(config: Path, backend: str, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, int]:
    """Torques [(K, na)] of ``backend`` at the states (q[k], v[k]) of k < K = len(q) − 1,
    and its failed QPs (module docstring, step 2)."""
    from wbc.scenarios import Experiment

    experiment = Experiment.from_file(config, _overrides(backend))
    world, dt = experiment.world, experiment.config.dt
    torque_controller = world.get_controller("lqp")
    torques = np.zeros((len(q) - 1, experiment.model.na))
    for k in range(len(q) - 1):
        world.q, world.v = q[k], v[k]
        experiment.measurements.update()
        experiment.events.update(world.t)
        world.step(dt)
        torques[k] = torque_controller.tau
    return torques, experiment.controller.failure_count


def _max_difference(a: np.ndarray, b: np.ndarray) -> float:
    rows = min(len(a), len(b))
    return float(np.abs(a[:rows] - b[:rows]).max()) if rows else math.nan


def _micro(value) -> float:
    return math.nan if value is None else 1e6 * float(value)


def run_closed_loop(config: Path, backends: Sequence[str],
                    progress: Callable[[str], None] | None = None) -> list[ClosedLoopResult]:
    """Run, then replay, ``config`` with each backend (module docstring)."""
    from wbc.scenarios import Experiment

    if REFERENCE_BACKEND not in backends:
        backends = [REFERENCE_BACKEND, *backends]
    order = [REFERENCE_BACKEND, *[b for b in backends if b != REFERENCE_BACKEND]]
    results = []
    with tempfile.TemporaryDirectory(prefix="wbc_closed_loop_") as folder, \
            warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # failed QPs: counted in the results
        runs = {}
        for backend in order:
            out = Path(folder) / backend
            result = Experiment.from_file(config, _overrides(backend)).run(out, plots=False)
            runs[backend] = (result, _logged_run(result.log_path))
            if progress is not None:
                progress(f"{config.stem} {backend}: run {'passed' if result.passed else 'FAILED'}")
        q_ref, v_ref, tau_ref = runs[REFERENCE_BACKEND][1]
        reference_torques = tau_ref[1:]
        peak = float(np.abs(reference_torques).max())
        for backend in order:
            result, (_, _, tau) = runs[backend]
            torques, replay_failures = replay(config, backend, q_ref, v_ref)
            metrics = result.metrics
            results.append(ClosedLoopResult(
                scenario=config.stem, backend=backend, tolerance=FINEST_TOLERANCE[backend],
                passed=result.passed, qp_failures=int(metrics["qp_failures"]),
                step_mean_us=_micro(metrics.get("control_step_mean")),
                step_median_us=_micro(metrics.get("control_step_median")),
                step_p99_us=_micro(metrics.get("control_step_p99")),
                replay_torque_error=_max_difference(torques, reference_torques),
                replay_failures=int(replay_failures),
                closed_loop_torque_error=_max_difference(tau[1:], reference_torques),
                reference_peak_torque=peak, error=result.error))
            if progress is not None:
                progress(f"{config.stem} {backend}: replay error "
                         f"{results[-1].replay_torque_error:.2e} N·m")
    return [r for b in backends for r in results if r.backend == b]
