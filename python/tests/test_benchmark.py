"""A benchmark, printed (no timed assertion): 1,000,000 `verdicts` against the CLI's
per-grasp figures (`trigrasp bench`, `trigrasp sample --verdicts-only`) and against the
same test in pure numpy/scipy (qhull and linprog per grasp, on a subset, extrapolated).
"""

import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

import trigrasp as tg
from conftest import BENCH_LINES, SCENARIOS

N = 1_000_000


def best_of(k, f):
    """The least wall time of k runs of f, and its last result."""
    best, out = float("inf"), None
    for _ in range(k):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return best, out


ONE_CORE = """
import time, trigrasp as tg
p, n = tg.random_grasps(tg.Polygon.trapezoid(), 200_000, seed=1)
for m in ("wrench", "paper"):
    best = 1e9
    for _ in range(3):
        t = time.perf_counter(); tg.verdicts(p, n, 10.0, method=m); best = min(best, time.perf_counter() - t)
    print(m, 1e9 * best / len(p))
"""


def one_core_ns():
    """ns per grasp of `verdicts` on one core (a fresh interpreter, RAYON_NUM_THREADS=1)."""
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", ONE_CORE], env=env, capture_output=True, text=True, check=True)
    return {m: float(x) for m, x in (line.split() for line in out.stdout.splitlines())}


def primitive_wrenches(points, normals, half_angle_deg):
    """The six wrenches (f, c x f) of the cone edges, numpy, shape (N, 6, 3)."""
    a = np.radians(half_angle_deg)
    u = normals / np.linalg.norm(normals, axis=-1, keepdims=True)
    t = np.stack([-u[..., 1], u[..., 0]], axis=-1)
    edges = np.stack([np.cos(a) * u + np.sin(a) * t, np.cos(a) * u - np.sin(a) * t], axis=2)
    c = np.repeat(points[:, :, None, :], 2, axis=2)
    torque = c[..., 0] * edges[..., 1] - c[..., 1] * edges[..., 0]
    return np.concatenate([edges, torque[..., None]], axis=-1).reshape(len(points), 6, 3)


def qhull_verdict(w):
    """Force closure iff the origin is strictly inside the hull of the six wrenches."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(w)
    except QhullError:
        return False  # flat: no interior
    return bool(np.all(hull.equations[:, 3] < -1e-12))


def linprog_verdict(w):
    """max t: sum l_i w_i = 0, sum l_i = 1, l_i >= t; force closure iff t > 0 and the
    wrenches span R^3."""
    from scipy.optimize import linprog

    if np.linalg.matrix_rank(w, tol=1e-12) < 3:
        return False
    a_eq = np.zeros((4, 7))
    a_eq[:3, :6] = w.T
    a_eq[3, :6] = 1.0
    a_ub = np.hstack([-np.eye(6), np.ones((6, 1))])  # t - l_i <= 0
    r = linprog([0] * 6 + [-1], A_ub=a_ub, b_ub=np.zeros(6), A_eq=a_eq, b_eq=[0, 0, 0, 1],
                bounds=[(0, None)] * 6 + [(None, None)], method="highs")
    return r.status == 0 and -r.fun > 1e-12


def test_benchmark_one_million_verdicts(cli, tmp_path):
    sc = tg.Scenario.load(SCENARIOS / "paper-trapezoid.toml")
    t_draw, (points, normals) = best_of(1, lambda: tg.random_grasps(sc, N, seed=1))
    t_wrench, wrench = best_of(2, lambda: tg.verdicts(points, normals, 10.0))
    t_paper, paper = best_of(2, lambda: tg.verdicts(points, normals, 10.0, method="paper"))
    t_both, _ = best_of(1, lambda: tg.verdicts(points, normals, 10.0, method="both"))
    assert np.array_equal(paper == 1, wrench == 1)
    threads = os.cpu_count()
    bench = json.loads(cli("bench", "--json", "--grasps", 20000, "--lp-grasps", 10).stdout)
    ns = bench["ns_per_grasp"]
    one = one_core_ns()

    def sample_run():
        r = cli("sample", SCENARIOS / "paper-trapezoid.toml", "--grasps", N, "--verdicts-only", "--json",
                check=False)
        assert r.returncode in (0, 1), r.stderr
        return json.loads(r.stdout)

    t_sample, summary = best_of(1, sample_run)
    assert summary["force_closure"] == int((paper == 1).sum())
    per = lambda t: 1e9 * t / N  # noqa: E731
    lines = [
        f"1,000,000 trapezoid grasps, {threads} cores (ns per grasp, wall clock):",
        f"  random_grasps                      {per(t_draw):8.1f}",
        f"  verdicts(method='wrench')          {per(t_wrench):8.1f}   (one core: {one['wrench']:.0f};"
        f" CLI bench, one core, grasps pre-built: {ns['wrench']:.0f}; ratio {one['wrench'] / ns['wrench']:.2f})",
        f"  verdicts(method='paper')           {per(t_paper):8.1f}   (one core: {one['paper']:.0f};"
        f" CLI bench, one core, grasps pre-built: {ns['paper']:.0f}; ratio {one['paper'] / ns['paper']:.2f})",
        f"  random_grasps + verdicts('both')   {per(t_draw + t_both):8.1f}   (CLI sample --verdicts-only:"
        f" {per(t_sample):.1f} incl. process start; ratio {(t_draw + t_both) / t_sample:.2f})",
    ]
    try:
        import scipy  # noqa: F401
    except ImportError:
        lines.append("  scipy not installed: no numpy/scipy comparison")
    else:
        w = primitive_wrenches(points[:2000], normals[:2000], 10.0)
        t_q, q = best_of(1, lambda: [qhull_verdict(x) for x in w])
        t_l, lp = best_of(1, lambda: [linprog_verdict(x) for x in w[:300]])
        ref = wrench[:2000] == 1
        per_q, per_l = 1e9 * t_q / 2000, 1e9 * t_l / 300
        lines += [
            f"  scipy qhull per grasp (2,000)      {per_q:8.0f}   (x{per_q / per(t_wrench):.0f} verdicts;"
            f" 1e6 extrapolated {per_q * N / 1e9:.0f} s; agrees on {np.mean(np.array(q) == ref):.4f})",
            f"  scipy linprog per grasp (300)      {per_l:8.0f}   (x{per_l / per(t_wrench):.0f} verdicts;"
            f" 1e6 extrapolated {per_l * N / 1e9:.0f} s; agrees on {np.mean(np.array(lp) == ref[:300]):.4f})",
        ]
    BENCH_LINES.extend(lines)
    print("\n".join(lines))
