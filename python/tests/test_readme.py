"""The README's Python example prints what `trigrasp sample` prints for the same grasps."""

import json
import re
import subprocess
import sys

from conftest import REPO, SCENARIOS


def readme_example():
    text = (REPO / "README.md").read_text()
    section = text.split("## Python: `pip install ./python`", 1)[1].split("\n## ", 1)[0]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_readme_example_prints_samples_fractions_and_median(cli):
    out = subprocess.run([sys.executable, "-c", readme_example()], cwd=REPO, capture_output=True,
                         text=True, check=True).stdout.split()
    s = json.loads(cli("sample", SCENARIOS / "paper-trapezoid.toml", "--grasps", 100000, "--json",
                       check=False).stdout)
    assert out == [f"{s['fc_fraction']:.4f}", f"{s['wrench_fc_fraction']:.4f}",
                   f"{s['measures']['epsilon']['median']:.4f}"]
    assert out[0] == "0.1394"
