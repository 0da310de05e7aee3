"""benches/side_by_side.py, small: it runs, and its numpy, qhull and linprog answers agree
with `analyze` (the timings it prints are for BENCHMARKS.md, not asserted)."""

import json
import subprocess
import sys

from conftest import BENCH_LINES, REPO, cli_path


def test_side_by_side_agrees_with_analyze():
    script = REPO / "benches" / "side_by_side.py"
    r = subprocess.run(
        [sys.executable, str(script), "--bin", str(cli_path()), "--grasps", "1500", "--lp-grasps", "200", "--json"],
        capture_output=True, text=True, timeout=600,
    )
    assert r.returncode == 0, r.stderr
    fig = json.loads(r.stdout)
    assert fig["grasps"] == 1500
    assert fig["epsilon_max_abs_difference"]["numpy"] <= 1e-9
    if "scipy" not in fig:  # scipy installed: qhull and linprog ran
        assert fig["epsilon_max_abs_difference"]["qhull"] <= 1e-9
        assert fig["linprog_verdict_disagreements"] == 0
        assert fig["lp_grasps"] == 200
    ns = fig["ns_per_grasp"]
    BENCH_LINES.append(
        "side_by_side.py, 1,500 grasps (CPU ns per grasp): analyze all measures "
        f"{ns['analyze_all_measures_one_thread']:.0f}, numpy epsilon {ns['numpy_epsilon_vectorised']:.0f}"
    )
