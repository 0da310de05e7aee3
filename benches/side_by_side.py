#!/usr/bin/env python3
"""trigrasp `analyze` against what a numpy/scipy user writes, on the same grasps.

    python3 benches/side_by_side.py [--bin target/release/trigrasp] [--grasps 20000]
                                    [--lp-grasps 20000] [--json]

The grasps are `trigrasp sample scenarios/paper-trapezoid.toml --seed 1` (half-angle 10°,
torque about the trapezoid's centroid, scale 1): `analyze` reads them back, and the
Python side computes from the same CSV:

- Ferrari–Canny ε (L1), vectorised numpy: the largest origin-centred ball in the hull of
  the six cone-edge wrenches, as the minimum over the 20 triples' facet normals of the
  support function (the formula of trigrasp's docs; all grasps at once);
- the same ε by scipy's qhull, one `ConvexHull` per grasp (the usual recipe);
- the force-closure verdict by scipy's `linprog` (HiGHS), one LP per grasp.

Timings are CPU time per grasp (user + system, so that another job on a shared machine
does not stretch one side more than the other): `analyze` on one thread
(`RAYON_NUM_THREADS=1`; process start, reading and writing its files included), numpy as
it runs (`OMP_NUM_THREADS=1` is set, so its BLAS uses one thread too). It checks that the
answers agree (ε to 1e-9, verdicts exactly) and prints the ratios BENCHMARKS.md quotes.
Without numpy it exits 0 with a message; without scipy it skips qhull and linprog.
"""

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import csv
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def timed(f):
    """(CPU seconds of this process and its finished children, result of f).

    CPU time, not wall clock: on a shared machine another job's load stretches the wall
    clock of both sides unevenly, but not their CPU time."""
    import resource

    def cpu():
        me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime

    t = cpu()
    out = f()
    return cpu() - t, out


def run(cmd, threads=None):
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    r = subprocess.run([str(c) for c in cmd], env=env, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed ({r.returncode}): {r.stderr}")
    return r


def load(path, np):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    col = lambda k: np.array([float(r[k]) for r in rows])  # noqa: E731
    points = np.stack([np.stack([col(f"x{i}"), col(f"y{i}")], -1) for i in (1, 2, 3)], 1)
    normals = np.stack([np.stack([col(f"nx{i}"), col(f"ny{i}")], -1) for i in (1, 2, 3)], 1)
    frame = (col("ref_x"), col("ref_y"), col("torque_scale"))
    return rows, points, normals, col("half_angle_deg"), frame


def wrenches(points, normals, half_angle_deg, frame, np):
    """(N, 6, 3): (f, (c − ref) × f / scale) for the two edges of each finger's cone."""
    a = np.radians(half_angle_deg)[:, None, None]
    u = normals / np.linalg.norm(normals, axis=-1, keepdims=True)
    t = np.stack([-u[..., 1], u[..., 0]], axis=-1)
    e1 = np.cos(a) * u - np.sin(a) * t
    e2 = np.cos(a) * u + np.sin(a) * t
    edges = np.stack([e1, e2], axis=2)  # (N, 3, 2, 2)
    ref = np.stack([frame[0], frame[1]], -1)[:, None, None, :]
    r = points[:, :, None, :] - ref
    torque = (r[..., 0] * edges[..., 1] - r[..., 1] * edges[..., 0]) / frame[2][:, None, None]
    return np.concatenate([edges, torque[..., None]], axis=-1).reshape(len(points), 6, 3)


def epsilon_numpy(w, np):
    """L1 ε of each grasp, vectorised: min over the 20 triples' normals n of
    min(h(n̂), h(−n̂)), h the support function; 0 where the origin is not inside."""
    from itertools import combinations

    tri = np.array(list(combinations(range(6), 3)))
    a, b, c = w[:, tri[:, 0]], w[:, tri[:, 1]], w[:, tri[:, 2]]
    n = np.cross(b - a, c - a)  # (N, 20, 3)
    length = np.linalg.norm(n, axis=-1, keepdims=True)
    u = np.divide(n, length, out=np.zeros_like(n), where=length > 0)
    d = np.einsum("nkj,nij->nki", u, w)  # (N, 20, 6)
    h = np.minimum(d.max(-1), -d.min(-1))
    h = np.where(length[..., 0] > 0, h, np.inf)
    return np.maximum(h.min(-1), 0.0)


def epsilon_qhull(w, np):
    from scipy.spatial import ConvexHull, QhullError

    out = np.zeros(len(w))
    for k, x in enumerate(w):
        try:
            hull = ConvexHull(x)
        except QhullError:
            continue  # flat: no interior, ε = 0
        out[k] = max(0.0, -hull.equations[:, 3].max())
    return out


def linprog_force_closure(w, np):
    """max t: Σ λ_i w_i = 0, Σ λ_i = 1, λ_i ≥ t; force closure iff the wrenches span R³
    and t > 1e-9."""
    from scipy.optimize import linprog

    a_ub = np.hstack([-np.eye(6), np.ones((6, 1))])
    out = np.zeros(len(w), dtype=bool)
    for k, x in enumerate(w):
        if np.linalg.matrix_rank(x, tol=1e-12) < 3:
            continue
        a_eq = np.zeros((4, 7))
        a_eq[:3, :6] = x.T
        a_eq[3, :6] = 1.0
        r = linprog([0] * 6 + [-1], A_ub=a_ub, b_ub=np.zeros(6), A_eq=a_eq, b_eq=[0, 0, 0, 1],
                    bounds=[(0, None)] * 6 + [(None, None)], method="highs")
        out[k] = r.status == 0 and -r.fun > 1e-9
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=ROOT / "target" / "release" / "trigrasp")
    ap.add_argument("--grasps", type=int, default=20_000)
    ap.add_argument("--lp-grasps", type=int, default=None, help="LPs on the first N grasps (default: all)")
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    args = ap.parse_args()
    try:
        import numpy as np
    except ImportError:
        print("numpy is not installed: nothing to compare (pip install numpy scipy)")
        return 0
    n = args.grasps
    with tempfile.TemporaryDirectory() as tmp:
        grasps, out = Path(tmp) / "grasps.csv", Path(tmp) / "out.csv"
        run([args.bin, "sample", ROOT / "scenarios" / "paper-trapezoid.toml", "--grasps", n, "--seed", 1,
             "--no-expect", "--verdicts-only", "--output", grasps])
        analyze = lambda *extra: timed(  # noqa: E731
            lambda: run([args.bin, "analyze", "-i", grasps, "-o", out, *extra], threads=1))
        t_all = min(analyze()[0] for _ in range(3))
        with open(out, newline="") as f:
            mine = list(csv.DictReader(f))
        t_eps = min(analyze("--columns", "id,wrench,epsilon")[0] for _ in range(3))
        rows, points, normals, half, frame = load(grasps, np)
    t_load, w = timed(lambda: wrenches(points, normals, half, frame, np))
    t_np, eps_np = timed(lambda: epsilon_numpy(w, np))
    t_np = min(t_np, *(timed(lambda: epsilon_numpy(w, np))[0] for _ in range(2)))
    eps_mine = np.array([float(r["epsilon"]) for r in mine])
    fc_mine = np.array([r["wrench"] == "force_closure" for r in mine])
    per = lambda t, k=n: 1e9 * t / k  # noqa: E731
    fig = {
        "grasps": n,
        "ns_per_grasp": {
            "analyze_all_measures_one_thread": per(t_all),
            "analyze_wrench_epsilon_one_thread": per(t_eps),
            "numpy_epsilon_vectorised": per(t_np),
            "numpy_wrenches": per(t_load),
        },
        "epsilon_max_abs_difference": {"numpy": float(np.abs(eps_np - eps_mine).max())},
        "ratios": {"numpy_epsilon_over_analyze_all": t_np / t_all,
                   "numpy_epsilon_over_analyze_epsilon": t_np / t_eps},
    }
    try:
        import scipy  # noqa: F401
    except ImportError:
        fig["scipy"] = "not installed: qhull and linprog skipped"
    else:
        t_q, eps_q = timed(lambda: epsilon_qhull(w, np))
        k = n if args.lp_grasps is None else min(n, args.lp_grasps)
        t_l, fc_l = timed(lambda: linprog_force_closure(w[:k], np))
        fig["ns_per_grasp"]["qhull_epsilon_per_grasp"] = per(t_q)
        fig["ns_per_grasp"]["linprog_verdict_per_grasp"] = per(t_l, k)
        fig["lp_grasps"] = k
        fig["epsilon_max_abs_difference"]["qhull"] = float(np.abs(eps_q - eps_mine).max())
        fig["linprog_verdict_disagreements"] = int((fc_l != fc_mine[:k]).sum())
        fig["ratios"]["qhull_epsilon_over_analyze_all"] = t_q / t_all
        fig["ratios"]["linprog_over_analyze_all"] = per(t_l, k) / per(t_all)
    if args.json:
        print(json.dumps(fig, indent=2))
    else:
        print(f"{n} trapezoid grasps at 10° (sample --seed 1), CPU time, ns per grasp:")
        for name, v in fig["ns_per_grasp"].items():
            print(f"  {name:<38} {v:>12.0f}")
        for name, v in fig["ratios"].items():
            print(f"  {name:<38} {v:>12.2f}x")
        for name, v in fig["epsilon_max_abs_difference"].items():
            print(f"  epsilon, max |{name} - analyze|{'':<14} {v:>12.2e}")
        if "linprog_verdict_disagreements" in fig:
            print(f"  linprog verdicts differing from analyze: {fig['linprog_verdict_disagreements']} of {fig['lp_grasps']}")
    bad = [k for k, v in fig["epsilon_max_abs_difference"].items() if not v <= 1e-9]
    if bad or fig.get("linprog_verdict_disagreements", 0):
        print(f"answers differ: {bad or 'linprog verdicts'}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
