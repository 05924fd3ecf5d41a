"""Early checks of QP data: float arrays of the expected shape, finite where required."""

from __future__ import annotations

import numpy as np

from wbc.exceptions import DimensionError, NonFiniteError


def _describe_bad(array: np.ndarray, bad: np.ndarray) -> str:
    indices = np.argwhere(bad)[:5]
    where = ", ".join(str(tuple(int(i) for i in idx)) if idx.size > 1 else str(int(idx[0]))
                      for idx in indices)
    more = ", ..." if bad.sum() > 5 else ""
    return f"{int(bad.sum())} non-finite entries (at {where}{more})"


def as_matrix(value: object, owner: str, field: str, columns: int | None) -> np.ndarray:
    """``value`` as a 2-D float array with ``columns`` columns, finite, or raise naming it."""
    array = np.asarray(value, dtype=float)
    if array.ndim != 2 or (columns is not None and array.shape[1] != columns):
        expected = f"(m, {columns})" if columns is not None else "(m, n)"
        raise DimensionError(f"{owner}: {field} must have shape {expected}, got {array.shape}")
    if not np.isfinite(array).all():
        raise NonFiniteError(f"{owner}: {field} has {_describe_bad(array, ~np.isfinite(array))}")
    return array


def as_vector(value: object, owner: str, field: str, size: int,
              allow: str = "finite") -> np.ndarray:
    """``value`` as a float vector of ``size``, or raise naming it.

    ``allow`` is ``"finite"`` (every entry finite), ``"lower"`` (−inf allowed: a lower
    bound) or ``"upper"`` (+inf allowed: an upper bound). NaN is never allowed.
    """
    array = np.asarray(value, dtype=float)
    if array.shape != (size,):
        raise DimensionError(f"{owner}: {field} must have shape ({size},), got {array.shape}")
    if allow == "finite":
        bad = ~np.isfinite(array)
    elif allow == "lower":
        bad = np.isnan(array) | (array == np.inf)
    elif allow == "upper":
        bad = np.isnan(array) | (array == -np.inf)
    else:
        raise ValueError(f"unknown finiteness rule {allow!r}")
    if bad.any():
        rule = {"finite": "", "lower": " (−inf is allowed in a lower bound)",
                "upper": " (+inf is allowed in an upper bound)"}[allow]
        raise NonFiniteError(f"{owner}: {field} has {_describe_bad(array, bad)}{rule}")
    return array
