"""Shared helpers: the trigrasp CLI (the oracle every test compares with), CSV parsing,
and the benchmark lines printed at the end of the run."""

import csv
import io
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "scenarios"

#: Lines the benchmark adds, printed in pytest's terminal summary.
BENCH_LINES = []


def cli_path():
    """The CLI: $TRIGRASP_BIN, else the workspace's release build."""
    return pathlib.Path(os.environ.get("TRIGRASP_BIN", REPO / "target" / "release" / "trigrasp"))


@pytest.fixture(scope="session")
def cli():
    path = cli_path()
    if not path.exists():
        pytest.fail(f"{path} not found: run `cargo build --release` or set TRIGRASP_BIN")

    def run(*args, check=True):
        p = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"trigrasp {' '.join(map(str, args))}: {p.stderr}")
        return p

    return run


def read_csv(path_or_text):
    """A CSV as a dict of columns (lists of text)."""
    text = path_or_text if "\n" in str(path_or_text) else pathlib.Path(path_or_text).read_text()
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    return {h: [r[k] for r in body] for k, h in enumerate(header)}


def floats(column):
    """CSV text as float64: the CLI prints shortest round-trip floats, so this is exact."""
    return np.array([float(x) if x != "" else np.nan for x in column], dtype=np.float64)


VERDICT_CODES = {"force_closure": 1, "marginal": 0, "none": -1}


def verdict_codes(column):
    return np.array([VERDICT_CODES[v] for v in column], dtype=np.int8)


def grasp_arrays(table):
    """points, normals (N, 3, 2) and half-angles (N,) of a grasp CSV."""
    points = np.stack(
        [np.stack([floats(table[f"x{f}"]), floats(table[f"y{f}"])], axis=1) for f in (1, 2, 3)],
        axis=1,
    )
    normals = np.stack(
        [np.stack([floats(table[f"nx{f}"]), floats(table[f"ny{f}"])], axis=1) for f in (1, 2, 3)],
        axis=1,
    )
    return points, normals, floats(table["half_angle_deg"])


def same_bits(a, b):
    """Equal bit for bit (NaN and infinities included)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))


def pytest_terminal_summary(terminalreporter):
    if BENCH_LINES:
        terminalreporter.section("trigrasp benchmark")
        for line in BENCH_LINES:
            terminalreporter.write_line(line)
