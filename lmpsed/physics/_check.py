"""Input validation shared by the ``lmpsed.physics`` relations.

Every public relation passes its arguments through :func:`check` (or :func:`check_dim`), so a physically
meaningless value fails early with a ``ValueError`` that names the argument and the allowed range.
"""
import numpy as np


def _interval(gt, ge, lt, le):
    lo = f"({gt:g}" if gt is not None else (f"[{ge:g}" if ge is not None else "(-inf")
    hi = f"{lt:g})" if lt is not None else (f"{le:g}]" if le is not None else "inf)")
    return f"{lo}, {hi}"


def check(name, value, *, gt=None, ge=None, lt=None, le=None, hint=""):
    """Return ``value`` as float (scalar) or float array after checking ``gt < value <= le`` style bounds.

    Non-finite values are always refused. ``hint`` names the bounds when they come from other arguments,
    e.g. ``hint="[-r_s, d_w0)"``.
    """
    arr = np.asarray(value, dtype=float)
    bad = ~np.isfinite(arr)
    if gt is not None:
        bad |= ~(arr > gt)
    if ge is not None:
        bad |= ~(arr >= ge)
    if lt is not None:
        bad |= ~(arr < lt)
    if le is not None:
        bad |= ~(arr <= le)
    if np.any(bad):
        got = arr if arr.ndim == 0 else arr[bad].flat[0]
        where = f" {hint} =" if hint else ""
        raise ValueError(f"{name} must be in{where} {_interval(gt, ge, lt, le)}, got {float(got):g}")
    return float(arr) if arr.ndim == 0 else arr


def check_differ(name, value, other_name, other):
    """Refuse ``value == other`` where a relation divides by their difference."""
    if value == other:
        raise ValueError(f"{name} must differ from {other_name} (both {value:g}): the relation divides by "
                         f"{name} - {other_name}")


def check_dim(dim, allowed=(2, 3)):
    """Refuse a space dimension outside ``allowed``."""
    if dim not in allowed:
        raise ValueError(f"dim must be one of {allowed}, got {dim!r}")
    return int(dim)


def result(x):
    """Return a 0-d result as a plain float, arrays unchanged."""
    x = np.asarray(x, dtype=float)
    return float(x) if x.ndim == 0 else x
