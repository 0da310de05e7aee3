"""Force closure against friction on the paper's trapezoid, from Python.

Run from the repository root after `pip install ./python`:

    python examples/python/friction_sweep.py [grasps] [out.png]

Prints the force-closure fraction of the same random grasps at each half-angle (the
numbers of `trigrasp sweep` and `trigrasp sample --half-angle`), checks it against the
critical half-angle of each grasp (a grasp is force closure at `a` exactly when its
critical half-angle is below `a`: one `measures` call predicts the whole curve), and plots
both with matplotlib when it is installed.
"""

# %% Set-up
import sys

import numpy as np

import trigrasp as tg

grasps = int(sys.argv[1]) if len(sys.argv) > 1 else 20_000
out = sys.argv[2] if len(sys.argv) > 2 else "friction_sweep.png"
sc = tg.Scenario.load("scenarios/paper-trapezoid.toml")
points, normals = tg.random_grasps(sc, grasps, seed=sc.seed)  # sample's grasps 0..grasps-1
half_angles = np.arange(1.0, 41.0, 1.0)

# %% One verdict call per half-angle (all cores, the GIL released)
paper, wrench = [], []
for a in half_angles:
    p, w = tg.verdicts(points, normals, a, method="both")
    paper.append((p == 1).mean())
    wrench.append((w == 1).mean())

# %% The whole curve from one measures call: force closure at a  <=>  critical < a.
# A grasp whose critical angle is a itself is only marginal at a; the trapezoid's 60°
# corners put many grasps exactly at 30°, whose computed critical angle may round a hair
# below it: hence the 1e-9° margin.
critical = tg.measures(points, normals, 10.0)["critical_half_angle_deg"]
predicted = [(critical < a - 1e-9).mean() for a in half_angles]

print(f"{grasps} trapezoid grasps (seed {sc.seed})")
print("half-angle  paper    wrench   critical<a")
for a, p, w, c in zip(half_angles, paper, wrench, predicted):
    print(f"{a:8.0f}°  {p:.4f}   {w:.4f}   {c:.4f}")
print("largest |wrench - (critical < a)|:", max(abs(w - c) for w, c in zip(wrench, predicted)))

# %% Plot, if matplotlib is there
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed: no plot")
else:
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(half_angles, wrench, label="exact wrench test")
    ax.plot(half_angles, paper, "--", label="paper's method")
    ax.plot(half_angles, predicted, ":", label="critical half-angle < a")
    ax.axvline(10, color="grey", lw=0.5)
    ax.scatter([10], [0.1394], color="k", zorder=3, label="Li, Jin & Liu (2003): 0.1394")
    ax.set_xlabel("friction half-angle a (degrees)")
    ax.set_ylabel("force-closure fraction")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote", out)
