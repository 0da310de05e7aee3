"""Three point fingers with Coulomb friction on a planar polygon: force closure?

The numbers are those of the ``trigrasp`` command line, from the same Rust core: the
exact wrench-space test, the method of Li, Jin & Liu (ICRA 2003), the measures (the
paper's alpha, Ferrari-Canny epsilon, the critical friction half-angle), the bounded-
force capacity, the random grasps of ``trigrasp sample`` and the rapier2d trials of
``trigrasp validate``.

Array conventions
-----------------
- ``points``, ``normals``: float arrays of shape (N, 3, 2): ``points[i, f]`` is the
  (x, y) of finger ``f`` of grasp ``i``, ``normals[i, f]`` its normal *into* the object,
  any length > 0 (it is normalised as the CLI normalises it).
- ``half_angle``: the friction cone's half-angle in degrees, strictly between 0 and 90,
  a scalar or shape (N,). The paper's "friction cone of 20 degrees" is half-angle 10;
  ``mu = tan(half_angle)``.
- Verdicts are int8: ``1`` force closure, ``0`` marginal, ``-1`` none.
- Anything that numpy reads as a float64 array is accepted; a C-contiguous or strided
  float64 array is read in place (never copied).
- Bad input raises ``ValueError`` naming the argument and the first bad index, in the
  CLI's words, e.g. ``normals[7, 2]: the contact normal is zero``.

Every batch function runs on all cores (rayon) with the GIL released.
"""

from __future__ import annotations

import operator
import os

import numpy as np

from . import _trigrasp
from ._trigrasp import TRIAL_COLUMNS, Polygon, Scenario, __version__

__all__ = [
    "FORCE_CLOSURE",
    "MARGINAL",
    "NONE",
    "TRIAL_COLUMNS",
    "Polygon",
    "Scenario",
    "measures",
    "random_grasps",
    "validate",
    "verdicts",
]

#: Verdict codes of :func:`verdicts` and :func:`measures`.
FORCE_CLOSURE, MARGINAL, NONE = 1, 0, -1


def _ragged_index(name, x):
    """The first element of a nested sequence whose shape differs from element 0's."""
    try:
        items = list(x)
    except TypeError:
        return None
    shapes = []
    for i, item in enumerate(items):
        try:
            shapes.append(np.shape(item))
        except ValueError:
            # The element itself is ragged: look inside it.
            inner = _ragged_index(f"{name}[{i}]", item)
            return inner or f"{name}[{i}]"
        if shapes[i] != shapes[0]:
            return f"{name}[{i}] has shape {shapes[i]} where {name}[0] has {shapes[0]}"
    return None


def _floats(name, x):
    """``x`` as a float64 array (no copy when it already is one), or a ValueError
    naming the argument."""
    if getattr(getattr(x, "dtype", None), "kind", None) == "c":
        raise ValueError(f"{name}: not an array of real numbers (complex dtype {x.dtype})")
    try:
        return np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError, OverflowError) as e:
        where = None
        if isinstance(x, (list, tuple)):
            where = _ragged_index(name, x)
        if where is not None:
            raise ValueError(f"{where}: a ragged nested sequence") from None
        raise ValueError(f"{name}: not an array of numbers ({e})") from None


def _scalar(name, x):
    a = _floats(name, x)
    if a.ndim != 0:
        raise ValueError(f"{name}: expected a number, got an array of shape {a.shape}")
    return float(a)


def _text(name, x):
    if not isinstance(x, str):
        raise ValueError(f"{name}: expected a string, got {type(x).__name__}")
    return x


def _count(name, x):
    try:
        n = operator.index(x)
    except TypeError:
        raise ValueError(f"{name}: expected an integer, got {type(x).__name__}") from None
    if not 0 <= n < 2**64:
        raise ValueError(f"{name}: must be in [0, 2^64), got {n}")
    return n


def verdicts(points, normals, half_angle, method="wrench"):
    """Force-closure verdicts of N grasps.

    Parameters
    ----------
    points, normals : array_like, shape (N, 3, 2)
        Contact points and inward normals (any length > 0).
    half_angle : float or array_like, shape (N,)
        Friction half-angle, degrees, in (0, 90).
    method : {"wrench", "paper", "both"}
        ``"wrench"``: the exact wrench-space test (origin strictly inside the hull of
        the six primitive wrenches). ``"paper"``: Li, Jin & Liu's method, by its batch
        path. ``"both"``: both, as a tuple ``(paper, wrench)``.

    Returns
    -------
    numpy.ndarray of int8, shape (N,), or a tuple of two
        1 force closure, 0 marginal, -1 none: the ``paper`` and ``wrench`` columns of
        ``trigrasp analyze``.

    Raises
    ------
    ValueError
        A wrong shape, a non-finite number, a zero normal, a half-angle outside (0, 90),
        contacts outside the exact range: naming the argument and the first bad index.
    """
    return _trigrasp.verdicts(
        _floats("points", points),
        _floats("normals", normals),
        _floats("half_angle", half_angle),
        _text("method", method),
    )


def measures(
    points,
    normals,
    half_angle,
    ref=None,
    torque_scale=1.0,
    force_limit=None,
    force_model="per_finger",
):
    """Both verdicts, the exact test's margin and the measures of N grasps: the numbers
    ``trigrasp analyze`` prints, bit for bit.

    Parameters
    ----------
    points, normals, half_angle
        As for :func:`verdicts`.
    ref : array_like, shape (2,) or (N, 2), optional
        The torque reference point of epsilon (default the origin, as ``analyze``
        without ``ref_x,ref_y``; a scenario's default is its polygon's centroid).
    torque_scale : float or array_like, shape (N,)
        Torques are divided by it (a length, e.g. the object's size), in [1e-100, 1e100].
    force_limit : float, optional
        With it, the bounded-force capacity: the least external wrench (in the torque
        frame's units) the grasp resists in its worst direction.
    force_model : {"per_finger", "total_normal"}
        What ``force_limit`` bounds: every finger's normal force (the simulator's
        model), or their sum.

    Returns
    -------
    dict of numpy.ndarray, shape (N,)
        ``paper``, ``wrench`` (int8 verdicts), ``wrench_margin`` (the exact test's
        signed margin), ``measure_deg`` (the paper's alpha, degrees, 0 unless the paper
        says force closure), ``epsilon``, ``epsilon_linf`` (Ferrari-Canny, L1 and
        L-infinity, 0 unless force closure), ``critical_half_angle_deg`` (the least
        half-angle that closes the grasp, ``inf`` where none below 90 does); with
        ``force_limit``: ``capacity`` and ``capacity_direction`` (shape (N, 3), a unit
        wrench ``(fx, fy, torque/torque_scale)`` of least capacity).
    """
    reference = None if ref is None else _floats("ref", ref)
    limit = None
    if force_limit is not None:
        limit = _scalar("force_limit", force_limit)
    return _trigrasp.measures(
        _floats("points", points),
        _floats("normals", normals),
        _floats("half_angle", half_angle),
        reference,
        _floats("torque_scale", torque_scale),
        limit,
        _text("force_model", force_model),
    )


def random_grasps(polygon, n, seed=1, start=0):
    """Grasps ``start .. start+n-1`` of the campaign ``seed`` on ``polygon``: exactly the
    grasps (same index, same bits) of ``trigrasp sample`` with that seed.

    Each contact is drawn uniformly by arc length on the boundary (never at a vertex);
    grasp ``i`` has its own ChaCha8 stream, so any slice of a campaign can be drawn.

    Parameters
    ----------
    polygon : Polygon or Scenario
    n : int
    seed : int
        The campaign seed (a scenario's ``[sampling] seed``; 1 by default, as theirs).
    start : int
        The index of the first grasp.

    Returns
    -------
    (points, normals) : two float64 arrays of shape (n, 3, 2)
        Normals are unit and inward.
    """
    if isinstance(polygon, Scenario):
        polygon = polygon.polygon
    if not isinstance(polygon, Polygon):
        raise ValueError(f"polygon: expected a Polygon or a Scenario, got {type(polygon).__name__}")
    return _trigrasp.random_grasps(
        polygon, _count("n", n), _count("seed", seed), _count("start", start)
    )


def _have_pandas():
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


def validate(
    scenario_or_arrays,
    wrenches=16,
    seed=None,
    *,
    grasps=None,
    band=0.1,
    slide=0.003,
    as_frame=None,
    **sim,
):
    """The rapier2d hold trials of ``trigrasp validate``, as the per-trial table.

    Parameters
    ----------
    scenario_or_arrays : Scenario, path, or (polygon, points, half_angle)
        A scenario (or its file), or a Polygon with explicit grasps: ``points`` of shape
        (N, 3, 2) on its boundary (normals are the polygon's) and one half-angle.
    wrenches : int
        Random external wrenches per grasp (``--wrenches``).
    seed : int, optional
        Seed of the sampled grasps and of the wrench streams (default the scenario's
        ``[sampling] seed``, 1 for arrays).
    grasps : int, optional
        How many grasps (default all explicit grasps, else ``[sampling] grasps``).
    band, slide : float
        As ``--band`` and ``--slide``.
    as_frame : bool, optional
        Return a pandas DataFrame (default: when pandas is installed).
    **sim
        ``[simulation]`` keys overriding the scenario's, e.g. ``load_ratio=0.02``.

    Returns
    -------
    dict of numpy.ndarray, or pandas.DataFrame
        The columns of ``trials.csv`` (:data:`TRIAL_COLUMNS`), one row per trial, the
        same values: numbers as float64 (NaN where the file has an empty field), the
        ``trial``, ``steps`` and ``extra_contacts`` counts as int64, and the categorical
        columns (``kind``, ``outcome``, ``agrees``...) as the file's text.
    """
    sc = scenario_or_arrays
    if isinstance(sc, (str, os.PathLike)):
        sc = Scenario.load(sc)
    elif isinstance(sc, tuple):
        if len(sc) != 3 or not isinstance(sc[0], Polygon):
            raise ValueError("scenario_or_arrays: expected a Scenario, a path or (polygon, points, half_angle)")
        polygon, points, half_angle = sc
        sc = _trigrasp.arrays_scenario(
            polygon, _floats("points", points), _scalar("half_angle", half_angle)
        )
    elif not isinstance(sc, Scenario):
        raise ValueError(
            f"scenario_or_arrays: expected a Scenario, a path or (polygon, points, half_angle), got {type(sc).__name__}"
        )
    table = _trigrasp.validate(
        sc,
        None if grasps is None else _count("grasps", grasps),
        _count("wrenches", wrenches),
        None if seed is None else _count("seed", seed),
        _scalar("band", band),
        _scalar("slide", slide),
        sim,
    )
    columns = {
        k: (np.asarray(v, dtype=object) if isinstance(v, list) else v) for k, v in table.items()
    }
    if as_frame is None:
        as_frame = _have_pandas()
    if as_frame:
        import pandas

        return pandas.DataFrame(columns, columns=list(TRIAL_COLUMNS))
    return columns
