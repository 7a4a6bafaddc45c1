"""Input checks shared by the interpolators.

Every check raises :class:`InterpolationInputError` (a ``ValueError``) whose message names the
argument and says what is allowed, so that bad input fails loudly instead of giving a wrong answer.
"""

from __future__ import annotations

import numpy as np

__all__ = ["InterpolationInputError"]

# Relative size of the smallest singular value of the centred coordinates below which a point set
# counts as collinear (well above float64 rounding, far below any usable aspect ratio).
COLLINEAR_RTOL = 1e-10


class InterpolationInputError(ValueError):
    """Invalid input to an interpolator; the message names the argument and what is allowed."""


def kernel_ready(v: np.ndarray) -> np.ndarray:
    """``v`` as a C-contiguous, writable array (a copy only if needed).

    The numba kernels then see one array type per argument and compile once (strided or
    read-only inputs would each add a compiled specialisation)."""
    if v.flags.c_contiguous and v.flags.writeable:
        return v
    return np.array(v, order="C")


def as_vector(name: str, a, *, min_size: int = 1) -> np.ndarray:
    """Return ``a`` as a finite 1-D float64 array of at least ``min_size`` entries."""
    try:
        v = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InterpolationInputError(f"{name}: must be an array of real numbers ({exc})") from None
    if v.ndim != 1:
        raise InterpolationInputError(f"{name}: must be one-dimensional, got shape {v.shape}")
    if v.size < min_size:
        raise InterpolationInputError(
            f"{name}: needs at least {min_size} values for this method, got {v.size}"
        )
    check_finite(name, v)
    return kernel_ready(v)


def check_finite(name: str, v: np.ndarray) -> None:
    """Raise if ``v`` holds NaN or infinity, naming the first bad index."""
    bad = ~np.isfinite(v)
    if bad.any():
        first = tuple(int(i) for i in np.unravel_index(int(np.argmax(bad)), v.shape))
        where = ", ".join(map(str, first))
        raise InterpolationInputError(
            f"{name}: must be finite (no NaN or inf); {name}[{where}] = {v[first]}"
        )


def check_same_size(names: tuple[str, ...], arrays: tuple[np.ndarray, ...]) -> None:
    """Raise unless all arrays have the same number of entries."""
    sizes = [a.size for a in arrays]
    if len(set(sizes)) != 1:
        desc = ", ".join(f"{n} has {s}" for n, s in zip(names, sizes))
        raise InterpolationInputError(f"{'/'.join(names)}: must have equal lengths; {desc}")


def scattered_points(xname: str, yname: str, x, y, *, min_size: int):
    """Validate scattered source coordinates: 1-D, equal length, finite, distinct, not collinear.

    Returns ``(x, y)`` as float64 arrays of shape (n,).
    """
    x = as_vector(xname, x)
    y = as_vector(yname, y)
    check_same_size((xname, yname), (x, y))
    if x.size < min_size:
        raise InterpolationInputError(
            f"{xname}/{yname}: this method needs at least {min_size} points, got {x.size}"
        )
    order = np.lexsort((y, x))
    same = (np.diff(x[order]) == 0.0) & (np.diff(y[order]) == 0.0)
    if same.any():
        k = int(np.argmax(same))
        i, j = sorted((int(order[k]), int(order[k + 1])))
        raise InterpolationInputError(
            f"{xname}/{yname}: points must be distinct; points {i} and {j} are both "
            f"({float(x[i])!r}, {float(y[i])!r})"
        )
    c = np.column_stack((x - x.mean(), y - y.mean()))
    s = np.linalg.svd(c, compute_uv=False)
    if s[0] == 0.0 or s[1] <= COLLINEAR_RTOL * s[0]:
        raise InterpolationInputError(
            f"{xname}/{yname}: points must not all lie on one straight line "
            f"(a surface over a line is undetermined)"
        )
    return x, y


def target_points(xname: str, yname: str, xi, yi):
    """Validate target coordinates of any (equal) shape.

    Returns ``(xi_flat, yi_flat, shape)`` with the flat arrays of shape (m,).
    """
    try:
        xa = np.asarray(xi, dtype=np.float64)
        ya = np.asarray(yi, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InterpolationInputError(
            f"{xname}/{yname}: must be arrays of real numbers ({exc})") from None
    if xa.shape != ya.shape:
        raise InterpolationInputError(
            f"{xname}/{yname}: must have the same shape; got {xa.shape} and {ya.shape}"
        )
    check_finite(xname, xa)
    check_finite(yname, ya)
    return kernel_ready(xa.ravel()), kernel_ready(ya.ravel()), xa.shape


def data_values(name: str, z, n: int, *, allow_columns: bool = False) -> np.ndarray:
    """Validate data values at ``n`` sources: shape (n,), or (n, k) if ``allow_columns``."""
    try:
        v = np.asarray(z, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InterpolationInputError(f"{name}: must be an array of real numbers ({exc})") from None
    ok_shape = v.ndim == 1 or (allow_columns and v.ndim == 2)
    if not ok_shape or v.shape[0] != n:
        allowed = f"({n},)" + (f" or ({n}, k)" if allow_columns else "")
        raise InterpolationInputError(f"{name}: must have shape {allowed}, got {v.shape}")
    check_finite(name, v)
    return kernel_ready(v)
