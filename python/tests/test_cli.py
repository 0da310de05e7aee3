"""Every function against the CLI on the same grasps: the same bits."""

import numpy as np
import pytest

import trigrasp as tg
from conftest import (
    SCENARIOS,
    floats,
    grasp_arrays,
    read_csv,
    same_bits,
    verdict_codes,
)

MEASURES = ["wrench_margin", "measure_deg", "epsilon", "epsilon_linf", "critical_half_angle_deg"]


@pytest.fixture(scope="module")
def trapezoid_sample(cli, tmp_path_factory):
    """`trigrasp sample` of 3,000 trapezoid grasps, seed 5, with the measures."""
    out = tmp_path_factory.mktemp("sample") / "grasps.csv"
    cli("sample", SCENARIOS / "paper-trapezoid.toml", "--grasps", 3000, "--seed", 5, "--output", out)
    return read_csv(out)


@pytest.mark.parametrize("name", ["paper-trapezoid", "l-shape", "hexagon", "triangle"])
def test_random_grasps_are_samples_stream(cli, tmp_path, name):
    out = tmp_path / "g.csv"
    # (500 grasps may fail a scenario's [expect] gate, exit 1: the file is written.)
    r = cli("sample", SCENARIOS / f"{name}.toml", "--grasps", 500, "--seed", 9, "--verdicts-only", "--output", out, check=False)
    assert r.returncode in (0, 1), r.stderr
    points, normals, _ = grasp_arrays(read_csv(out))
    sc = tg.Scenario.load(SCENARIOS / f"{name}.toml")
    p, n = tg.random_grasps(sc, 500, seed=9)
    assert same_bits(p, points) and same_bits(n, normals)
    # Any slice of the campaign is the same slice of the stream.
    p2, n2 = tg.random_grasps(sc.polygon, 100, seed=9, start=250)
    assert same_bits(p2, points[250:350]) and same_bits(n2, normals[250:350])


def test_verdicts_are_samples(trapezoid_sample):
    points, normals, half = grasp_arrays(trapezoid_sample)
    paper = verdict_codes(trapezoid_sample["paper"])
    wrench = verdict_codes(trapezoid_sample["wrench"])
    assert np.array_equal(tg.verdicts(points, normals, 10.0), wrench)
    assert np.array_equal(tg.verdicts(points, normals, half, method="paper"), paper)
    both = tg.verdicts(points, normals, half, method="both")
    assert np.array_equal(both[0], paper) and np.array_equal(both[1], wrench)
    assert both[0].dtype == np.int8 and (paper == 1).sum() > 300


def test_measures_are_analyzes_bit_for_bit(cli, tmp_path, trapezoid_sample):
    # The sample CSV carries the scenario's torque frame (the centroid); analyze re-reads it.
    src = tmp_path / "in.csv"
    header = list(trapezoid_sample)
    with open(src, "w") as f:
        f.write(",".join(header) + "\n")
        for row in zip(*trapezoid_sample.values()):
            f.write(",".join(row) + "\n")
    analyzed = read_csv(cli("analyze", "--input", src).stdout)
    points, normals, half = grasp_arrays(trapezoid_sample)
    ref = np.stack([floats(trapezoid_sample["ref_x"]), floats(trapezoid_sample["ref_y"])], axis=1)
    m = tg.measures(points, normals, half, ref=ref[0], torque_scale=1.0)
    for name in MEASURES:
        assert same_bits(m[name], floats(analyzed[name])), name
    assert np.array_equal(m["paper"], verdict_codes(analyzed["paper"]))
    assert np.array_equal(m["wrench"], verdict_codes(analyzed["wrench"]))


def test_per_grasp_friction_and_frames_are_analyzes(cli, tmp_path):
    """Contacts anywhere (analyze does not need a polygon), every argument per grasp."""
    rng = np.random.default_rng(7)
    n = 1500
    points = rng.uniform(-3, 3, (n, 3, 2))
    normals = -points + rng.normal(0, 0.5, (n, 3, 2))  # roughly inward, any length
    half = rng.uniform(1, 60, n)
    ref = rng.uniform(-1, 1, (n, 2))
    scale = rng.uniform(0.5, 4, n)
    src = tmp_path / "in.csv"
    cols = ["id"] + [f"{c}{f}" for f in (1, 2, 3) for c in ("x", "y", "nx", "ny")]
    cols += ["half_angle_deg", "ref_x", "ref_y", "torque_scale"]
    with open(src, "w") as f:
        f.write(",".join(cols) + "\n")
        for i in range(n):
            row = [str(i)]
            for k in range(3):
                row += [repr(float(v)) for v in (*points[i, k], *normals[i, k])]
            row += [repr(float(v)) for v in (half[i], *ref[i], scale[i])]
            f.write(",".join(row) + "\n")
    analyzed = read_csv(cli("analyze", "--input", src).stdout)
    m = tg.measures(points, normals, half, ref=ref, torque_scale=scale)
    for name in MEASURES:
        assert same_bits(m[name], floats(analyzed[name])), name
    paper, wrench = tg.verdicts(points, normals, half, method="both")
    assert np.array_equal(paper, verdict_codes(analyzed["paper"]))
    assert np.array_equal(wrench, verdict_codes(analyzed["wrench"]))
    assert (wrench == 1).any() and (wrench == -1).any()


def test_readme_fractions_are_samples(cli):
    import json

    sc = tg.Scenario.load(SCENARIOS / "paper-trapezoid.toml")
    points, normals = tg.random_grasps(sc, sc.sampling_grasps, seed=sc.seed)
    paper, wrench = tg.verdicts(points, normals, sc.half_angle, method="both")
    summary = json.loads(cli("sample", SCENARIOS / "paper-trapezoid.toml", "--verdicts-only", "--json").stdout)
    assert (paper == 1).mean() == summary["fc_fraction"]
    assert (wrench == 1).mean() == summary["wrench_fc_fraction"]
    assert round(summary["fc_fraction"], 4) == 0.1432


def test_scenario_load_is_checks(cli):
    path = SCENARIOS / "paper-fig8a.toml"
    sc = tg.Scenario.load(path)
    checked = read_csv(cli("check", path, "--csv").stdout)
    points, normals, half = grasp_arrays(checked)
    assert same_bits(sc.points, points) and same_bits(sc.normals, normals)
    assert sc.half_angle == half[0]
    assert sc.torque_reference == (float(checked["ref_x"][0]), float(checked["ref_y"][0]))
    assert sc.grasp_ids == checked["id"]
    m = tg.measures(sc.points, sc.normals, sc.half_angle, ref=sc.torque_reference, torque_scale=sc.torque_scale)
    for name in ["measure_deg", "epsilon", "epsilon_linf", "critical_half_angle_deg"]:
        assert same_bits(m[name], floats(checked[name])), name


def test_polygon_normals_are_the_samples_normals():
    p, n = tg.random_grasps(tg.Polygon.trapezoid(), 200, seed=3)
    assert same_bits(tg.Polygon.trapezoid().normals_at(p), n)
    sq = tg.Polygon([[0, 0], [2, 0], [2, 1], [0, 1]])
    assert (sq.perimeter, sq.area, sq.centroid, sq.is_convex, len(sq)) == (6.0, 2.0, (1.0, 0.5), True, 4)
    assert np.array_equal(sq.normals_at([[1, 0], [2, 0.5]]), [[0, 1], [-1, 0]])


def test_capacity_is_zero_exactly_off_force_closure():
    sc = tg.Scenario.load(SCENARIOS / "paper-trapezoid.toml")
    p, n = tg.random_grasps(sc, 400, seed=2)
    m = tg.measures(p, n, 10.0, ref=sc.torque_reference, force_limit=2.0, force_model="total_normal")
    fc = m["wrench"] == 1
    assert np.all(m["capacity"][~fc] == 0) and np.all(m["capacity"][fc] > 0)
    # Under a total normal budget B the worst capacity is B times the L1 epsilon's
    # support ratio: capacity = B * eps / cos(a) for L1 (Ferrari-Canny, sum of normals).
    expected = 2.0 * m["epsilon"][fc] / np.cos(np.radians(10.0))
    np.testing.assert_allclose(m["capacity"][fc], expected, rtol=1e-9)
    assert np.allclose(np.linalg.norm(m["capacity_direction"], axis=1), 1.0)


def test_validate_is_the_clis_trials_csv(cli, tmp_path):
    path = SCENARIOS / "trapezoid-validate.toml"
    out = tmp_path / "v"
    r = cli("validate", path, "--grasps", 5, "--wrenches", 3, "--load-ratio", 0.05, "--output", out, check=False)
    assert r.returncode in (0, 1), r.stderr
    expected = read_csv(out / "trials.csv")
    table = tg.validate(tg.Scenario.load(path), wrenches=3, grasps=5, load_ratio=0.05, as_frame=False)
    assert list(table) == list(tg.TRIAL_COLUMNS) == list(expected)
    assert len(table["trial"]) == len(expected["trial"]) > 15
    for name, column in expected.items():
        got = table[name]
        if got.dtype == object:
            assert list(got) == column, name
        elif got.dtype == np.int64:
            assert got.tolist() == [int(x) for x in column], name
        else:
            assert same_bits(got, floats(column)), name


def test_validate_on_arrays_is_validate_on_the_same_scenario(cli, tmp_path):
    poly = tg.Polygon.trapezoid()
    p, _ = tg.random_grasps(poly, 3, seed=1)
    table = tg.validate((poly, p, 10.0), wrenches=2, as_frame=False)
    sc = tmp_path / "s.toml"
    vs = ", ".join(f"[{float(x)!r}, {float(y)!r}]" for x, y in poly.vertices)
    grasps = "\n".join(
        "[[grasps]]\ncontacts = [" + ", ".join(f"[{float(x)!r}, {float(y)!r}]" for x, y in g) + "]" for g in p
    )
    sc.write_text(f'name = "t"\n[object]\nvertices = [{vs}]\n[friction]\nhalf_angle_deg = 10.0\n{grasps}\n')
    r = cli("validate", sc, "--wrenches", 2, "--output", tmp_path / "v", check=False)
    assert r.returncode in (0, 1), r.stderr
    expected = read_csv(tmp_path / "v" / "trials.csv")
    assert list(table["grasp_id"]) == expected["grasp_id"]
    assert same_bits(table["load_over_capacity"], floats(expected["load_over_capacity"]))
    assert list(table["outcome"]) == expected["outcome"]


def test_validate_returns_a_dataframe_only_with_pandas():
    sc = tg.Scenario.load(SCENARIOS / "paper-fig8a.toml")
    try:
        import pandas
    except ImportError:
        pandas = None
    table = tg.validate(sc, wrenches=1, grasps=1)
    if pandas is None:
        assert isinstance(table, dict)
    else:
        assert isinstance(table, pandas.DataFrame) and list(table.columns) == list(tg.TRIAL_COLUMNS)
    plain = tg.validate(sc, wrenches=1, grasps=1, as_frame=False)
    # Fig. 8(a) is force closure: one random wrench, no escape wrench.
    assert isinstance(plain, dict) and list(plain["kind"]) == ["random"]
