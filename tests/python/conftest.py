"""Fixtures of the Python tests: where the data and the command-line tools are.

Run by ctest (tests/python/CMakeLists.txt sets GARRT_BIN_DIR and PYTHONPATH), or by hand:
    PYTHONPATH=build/python GARRT_BIN_DIR=build/tools /usr/bin/python3 -m pytest tests/python
"""

import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def data_dir():
    return ROOT / "data"


@pytest.fixture(scope="session")
def bin_dir():
    return pathlib.Path(os.environ.get("GARRT_BIN_DIR", ROOT / "build" / "tools"))


@pytest.fixture(scope="session")
def run_tool(bin_dir):
    def run(tool, *args, check=True):
        r = subprocess.run([str(bin_dir / tool), *map(str, args)], capture_output=True, text=True)
        if check:
            assert r.returncode == 0, f"{tool} {' '.join(map(str, args))}: exit {r.returncode}: {r.stderr}"
        return r
    return run


def read_pose_csv(path):
    """x..qz columns and the rest of a pose CSV written by a garrt tool (no comment lines)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, table


@pytest.fixture(scope="session")
def validation_poses(tmp_path_factory, data_dir, run_tool):
    """300 poses drawn from the validation density (three components), as CSV and arrays."""
    path = tmp_path_factory.mktemp("validation") / "poses.csv"
    run_tool("garrt-sample", data_dir / "synthetic" / "validation.json", "-n", 300, "--seed", 11, "-q", "-o", path)
    header, table = read_pose_csv(path)
    assert header[:8] == ["x", "y", "z", "qw", "qx", "qy", "qz", "component"]
    return path, table[:, :7], table[:, 7].astype(int)


def interrupt_script(tmp_path, body, argument, ready):
    """Runs a Python script (``body``, which prints ``ready`` when its long call starts and exits 3 on
    KeyboardInterrupt), sends it SIGINT 1.5 s later; returns (exit code, stdout, stderr, seconds from
    the signal to the exit)."""
    script = tmp_path / "interrupted.py"
    script.write_text(textwrap.dedent(body))
    p = subprocess.Popen([sys.executable, str(script), str(argument)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == ready
    time.sleep(1.5)
    t0 = time.time()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    return p.returncode, out, err, time.time() - t0
