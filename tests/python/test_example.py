"""examples/python/plan_a_grasp.py runs to its end and draws something."""

import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np

from conftest import ROOT


def test_plan_a_grasp_example(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples/python/plan_a_grasp.py"), str(tmp_path)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "K = " in r.stdout and "exact_solution" in r.stdout
    img = mpimg.imread(tmp_path / "plan_a_grasp.png")
    assert img.shape[0] > 300 and img.shape[1] > 600
    assert np.std(img[..., :3]) > 0.05  # not a blank canvas
    assert (tmp_path / "mug_density.json").stat().st_size > 1000
