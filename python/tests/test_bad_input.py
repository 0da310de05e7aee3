"""Bad input is a ValueError naming the argument and the first bad index, in the CLI's
words; nothing crashes the interpreter."""

import numpy as np
import pytest

import trigrasp as tg
from conftest import SCENARIOS

N = 12


def fresh():
    return tg.random_grasps(tg.Polygon.trapezoid(), N, seed=1)


@pytest.fixture
def good():
    return fresh()


def message(f, *args, **kwargs):
    with pytest.raises(ValueError) as e:
        f(*args, **kwargs)
    return str(e.value)


@pytest.mark.parametrize("fn", [tg.verdicts, tg.measures])
def test_wrong_shapes_name_the_argument(good, fn):
    p, n = good
    assert message(fn, p[:, :2], n, 10.0) == "points: expected shape (N, 3, 2), got (12, 2, 2)"
    assert message(fn, p, n[..., :1], 10.0) == "normals: expected shape (N, 3, 2), got (12, 3, 1)"
    assert message(fn, p, n[:5], 10.0) == "normals: expected shape (12, 3, 2) like points, got (5, 3, 2)"
    assert message(fn, p.ravel(), n, 10.0) == "points: expected shape (N, 3, 2), got (72,)"
    assert message(fn, p, n, np.full(5, 10.0)) == (
        "half_angle: expected a scalar or shape (N,) with N = 12, got (5,)"
    )


def test_measures_frame_shapes(good):
    p, n = good
    assert message(tg.measures, p, n, 10.0, ref=[1, 2, 3]).startswith(
        "ref: expected shape (2,) or (N, 2) with N = 12, got (3,)"
    )
    assert message(tg.measures, p, n, 10.0, torque_scale=np.ones((N, 1))).startswith("torque_scale:")


def test_nan_and_infinity_name_the_first_bad_index(good):
    p, n = good
    p[7, 2, 1] = np.nan
    p[9, 0, 0] = np.nan
    assert message(tg.verdicts, p, n, 10.0) == "points[7, 2, 1]: NaN is not a finite number"
    p, n = fresh()
    n[3, 1, 0] = -np.inf
    assert message(tg.verdicts, p, n, 10.0, method="paper") == "normals[3, 1, 0]: -inf is not a finite number"
    assert message(tg.verdicts, p, n, np.nan) == "half_angle: NaN is not a finite number"


def test_zero_normal(good):
    p, n = good
    n[5, 2] = 0.0
    assert message(tg.measures, p, n, 10.0) == "normals[5, 2]: the contact normal is zero"


@pytest.mark.parametrize("bad", [0.0, 90.0, -3.0, 120.0])
def test_half_angle_out_of_range(good, bad):
    p, n = good
    expected = f"the friction half-angle must be strictly between 0 and 90 degrees, got {bad:g}"
    assert message(tg.verdicts, p, n, bad) == f"half_angle: {expected}"
    half = np.full(N, 10.0)
    half[[4, 8]] = bad
    assert message(tg.verdicts, p, n, half, method="both") == f"half_angle[4]: {expected}"
    half[4] = np.nan
    assert message(tg.verdicts, p, n, half) == "half_angle[4]: NaN is not a finite number"


def test_out_of_range_coordinates_and_frames(good):
    p, n = good
    p[2, 0] = [1e101, 0.0]
    assert message(tg.verdicts, p, n, 10.0).startswith("points[2]: contact 1 has a coordinate beyond ±1e100")
    p, n = fresh()
    assert message(tg.measures, p, n, 10.0, torque_scale=0.0).startswith(
        "torque_scale: the torque scale must be positive"
    )
    scale = np.ones(N)
    scale[6] = -1
    assert message(tg.measures, p, n, 10.0, torque_scale=scale).startswith("torque_scale[6]:")
    ref = np.zeros((N, 2))
    ref[1, 1] = np.inf
    assert message(tg.measures, p, n, 10.0, ref=ref) == "ref[1, 1]: inf is not a finite number"
    assert message(tg.measures, p, n, 10.0, ref=[np.nan, 0]) == "ref[0]: NaN is not a finite number"
    assert message(tg.measures, p, n, 10.0, ref=[1e101, 0]) == (
        "ref: the torque reference point has a coordinate beyond ±1e100"
    )


def test_ragged_lists_and_garbage_types(good):
    p, n = good
    ragged = p.tolist()
    ragged[3] = ragged[3][:2]
    assert message(tg.verdicts, ragged, n, 10.0) == (
        "points[3] has shape (2, 2) where points[0] has (3, 2): a ragged nested sequence"
    )
    deep = n.tolist()
    deep[1][2] = [1.0]
    assert message(tg.verdicts, p, deep, 10.0).startswith("normals[1]")
    assert message(tg.verdicts, "abc", n, 10.0).startswith("points: not an array of numbers")
    assert message(tg.verdicts, p, n, {"a": 1}).startswith("half_angle: not an array of numbers")
    assert message(tg.verdicts, p, n, 10.0, method="exact").startswith("method: must be")
    assert message(tg.verdicts, p, n, 10.0, method=3) == "method: expected a string, got int"
    assert message(tg.measures, p, n, 10.0, force_limit=1.0, force_model="x").startswith("force_model:")
    assert message(tg.measures, p, n, 10.0, force_limit=-1.0).startswith("force_limit:")


def test_messages_are_the_clis(cli, tmp_path, good):
    """The problem text is the one `analyze` prints for the same bad field."""
    p, n = good
    cases = [
        ("nx1", 0.0, "ny1", 0.0, "normals[0, 0]", "field nx1,ny1"),
        ("half_angle_deg", 90.0, None, None, "half_angle[0]", "field half_angle_deg"),
        ("torque_scale", 0.0, None, None, "torque_scale[0]", "field torque_scale"),
        ("x1", float("inf"), None, None, "points[0, 0, 0]", "field x1"),
    ]
    cols = ["id"] + [f"{c}{f}" for f in (1, 2, 3) for c in ("x", "y", "nx", "ny")]
    cols += ["half_angle_deg", "ref_x", "ref_y", "torque_scale"]
    for col, value, col2, value2, py_arg, cli_field in cases:
        row = {"id": "0", "half_angle_deg": 10.0, "ref_x": 0.0, "ref_y": 0.0, "torque_scale": 1.0}
        for f in range(3):
            row.update({f"x{f+1}": p[0, f, 0], f"y{f+1}": p[0, f, 1], f"nx{f+1}": n[0, f, 0], f"ny{f+1}": n[0, f, 1]})
        row[col] = value
        if col2:
            row[col2] = value2
        src = tmp_path / "bad.csv"
        src.write_text(",".join(cols) + "\n" + ",".join(repr(float(row[c])) if c != "id" else "0" for c in cols) + "\n")
        r = cli("analyze", "--input", src, check=False)
        assert r.returncode == 2
        cli_problem = r.stderr.strip().split(f"{cli_field}: ", 1)[1]
        normals = n[:1].copy()
        if col == "nx1":
            normals[0, 0] = 0.0
        points = p[:1].copy()
        if col == "x1":
            points[0, 0, 0] = np.inf
        half = np.array([90.0 if col == "half_angle_deg" else 10.0])
        scale = np.array([0.0 if col == "torque_scale" else 1.0])
        got = message(tg.measures, points, normals, half, ref=np.zeros((1, 2)), torque_scale=scale)
        assert got == f"{py_arg}: {cli_problem}"


def test_polygon_and_scenario_errors(tmp_path):
    assert message(tg.Polygon, [[0, 0], [1, 0]]) == "vertices: a polygon needs at least 3 vertices, got 2"
    # The core counts vertices from 1 in its messages, as every CLI message does.
    assert message(tg.Polygon, [[0, 0], [1, 0], [np.nan, 1]]) == "vertices: vertex 3 has a non-finite coordinate"
    assert message(tg.Polygon, [0, 1, 2]) == "vertices: expected shape (M, 2), got (3,)"
    assert message(tg.Polygon.trapezoid().normals_at, [[3, 1]]).startswith(
        "points[0]: the contact is not on the polygon boundary"
    )
    assert message(tg.Polygon.trapezoid().normals_at, [[[1, 0], [6, 0], [2, 0]]]) == (
        "points[0, 1]: the contact is at vertex 2, where the normal is undefined"
    )
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n[object]\nvertices = [[0, 0], [1, 0], [1, 1]]\n[friction]\nhalf_angle_deg = 95\n')
    assert message(tg.Scenario.load, bad).endswith(
        "[friction] half_angle_deg: the friction half-angle must be strictly between 0 and 90 degrees, got 95"
    )
    with pytest.raises(OSError):
        tg.Scenario.load(tmp_path / "missing.toml")
    assert message(tg.random_grasps, tg.Polygon.trapezoid(), -1).startswith("n: must be in")
    assert message(tg.random_grasps, "square", 3).startswith("polygon: expected a Polygon")


def test_validate_arguments():
    sc = tg.Scenario.load(SCENARIOS / "paper-fig8a.toml")
    assert message(tg.validate, sc, band=1.5) == "band: must be in [0, 1), got 1.5"
    assert message(tg.validate, sc, slide=0.5).startswith("slide: must be in [0, 0.1]")
    assert message(tg.validate, sc, wrenches=70000) == "wrenches: at most 65536, got 70000"
    assert message(tg.validate, sc, no_such_key=1.0).startswith("simulation: unknown field `no_such_key`")
    assert message(tg.validate, sc, mass=-1.0).startswith("simulation.mass")
    assert message(tg.validate, sc, mass="heavy") == "mass: expected a number, got str"
    poly = tg.Polygon.trapezoid()
    assert message(tg.validate, (poly, [[[3, 1], [1, 0], [2, 0]]], 10.0)).startswith(
        "points[0, 0]: the contact is not on the polygon boundary"
    )
    assert message(tg.validate, 42).startswith("scenario_or_arrays: expected")


def garbage(rng):
    """A random argument: any shape, dtype, nesting, value."""
    kind = rng.integers(0, 9)
    shape = tuple(int(s) for s in rng.integers(0, 4, rng.integers(0, 4)))
    if kind == 0:
        return rng.normal(0, 10.0 ** rng.integers(-5, 120), shape)
    if kind == 1:
        a = rng.normal(0, 1, shape)
        if a.size:
            a.flat[rng.integers(0, a.size)] = rng.choice([np.nan, np.inf, -np.inf, 0.0, 1e308])
        return a
    if kind == 2:
        return rng.integers(-5, 5, shape)
    if kind == 3:
        return rng.choice(["a", "1", "nan", ""], shape).tolist()
    if kind == 4:
        return [[rng.normal()] * int(rng.integers(0, 3)) for _ in range(int(rng.integers(0, 4)))]
    if kind == 5:
        return rng.choice([None, {}, object(), b"\x00", 1j, True, -1, 10**30])
    if kind == 6:
        return (rng.normal(0, 1, shape) + 1j).astype(complex)
    if kind == 7:
        return np.asfortranarray(rng.normal(0, 1, (int(rng.integers(0, 5)), 3, 2)))[::-1]
    return rng.normal(0, 1, (int(rng.integers(0, 5)), 3, 2)).astype(np.float32)


def test_random_garbage_never_crashes():
    rng = np.random.default_rng(2024)
    p, n = tg.random_grasps(tg.Polygon.trapezoid(), 4, seed=1)
    outcomes = {"ok": 0, "ValueError": 0}
    for _ in range(3000):
        args = [p, n, 10.0]
        for k in rng.choice(3, rng.integers(1, 4), replace=False):
            args[k] = garbage(rng)
        fn = [tg.verdicts, tg.measures][rng.integers(0, 2)]
        try:
            fn(*args)
            outcomes["ok"] += 1
        except ValueError:
            outcomes["ValueError"] += 1
        try:
            tg.Polygon(garbage(rng))
        except ValueError:
            pass
    assert outcomes["ValueError"] > 2000 and outcomes["ok"] > 0


def test_complex_arrays_are_refused_not_truncated(good):
    p, n = good
    assert message(tg.verdicts, p + 0j, n, 10.0).startswith("points: not an array of real numbers")
