#!/usr/bin/python3
"""The cost of fitting through Python: garrt.GraspDensity().fit vs garrt-fit on the same poses
(docs/benchmarks.md, "Python bindings").

20,000 poses drawn from data/synthetic/opo.json (garrt-sample, seed 3, the data of bench/fit_runs.py), both fits with the defaults,
seed 1 and --threads 2. Repetitions alternate the two programs (machines here are shared and noisy)
and the medians are compared. Three times per repetition:
  cli      wall time of the garrt-fit process (reads the CSV, fits, writes the density);
  py-fit   wall time of GraspDensity.fit(X) inside Python (X already in memory);
  py-all   wall time of a fresh `python3 -c` that imports garrt, reads the CSV with numpy, fits and saves.
The fitted components are checked to be identical (same seed, same data).

Run after scripts/build:
  /usr/bin/python3 bench/python_overhead.py [--reps 5] [--n 20000]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("GARRT_BUILD_DIR", os.path.join(ROOT, "build"))
OUT = os.path.join(ROOT, "out", "bench", "python")
sys.path.insert(0, os.path.join(BUILD, "python"))
import numpy as np  # noqa: E402
import garrt  # noqa: E402
import warnings  # noqa: E402
warnings.simplefilter("ignore", garrt.ConvergenceWarning)  # reported below from the record instead

PY_ALL = """
import sys, warnings, numpy as np, garrt
warnings.simplefilter("ignore", garrt.ConvergenceWarning)
X = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1, usecols=range(7))
garrt.GraspDensity(seed=1, threads=2, progress=False).fit(X).save(sys.argv[2])
"""


def timed(cmd, env=None):
    """Wall time of a command; exit 1 (garrt-fit: not converged, density written) is accepted."""
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, env=env, text=True)
    if p.returncode not in (0, 1):
        raise SystemExit("%s: exit %d: %s" % (cmd[0], p.returncode, p.stderr))
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--n", type=int, default=20000)
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    csv = os.path.join(OUT, "opo_%d.csv" % a.n)
    tools = os.path.join(BUILD, "tools")
    subprocess.run([os.path.join(tools, "garrt-sample"), os.path.join(ROOT, "data/synthetic/opo.json"), "-n",
                    str(a.n), "--seed", "3", "-q", "-o", csv], check=True)
    X = np.loadtxt(csv, delimiter=",", skiprows=1, usecols=range(7))
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD, "python"))
    cli_json, py_json, all_json = (os.path.join(OUT, f) for f in ("cli.json", "py.json", "all.json"))
    times = {"cli": [], "py-fit": [], "py-all": []}
    for rep in range(a.reps):
        times["cli"].append(timed([os.path.join(tools, "garrt-fit"), csv, "-o", cli_json, "--seed", "1",
                                   "--threads", "2", "-q"]))
        t0 = time.perf_counter()
        d = garrt.GraspDensity(seed=1, threads=2, progress=False).fit(X)
        times["py-fit"].append(time.perf_counter() - t0)
        d.save(py_json)
        times["py-all"].append(timed([sys.executable, "-c", PY_ALL, csv, all_json], env=env))
        print("rep %d: " % rep + "  ".join("%s %.3f s" % (k, v[-1]) for k, v in times.items()), flush=True)
    comps = [json.load(open(p))["components"] for p in (cli_json, py_json, all_json)]
    assert comps[0] == comps[1] == comps[2], "the three fits differ"
    med = {k: statistics.median(v) for k, v in times.items()}
    rec = json.load(open(cli_json))["fit"]
    print("\n%d poses, %d repetitions, K = %d, iterations per chain %d, converged %s; medians:" %
          (a.n, a.reps, len(comps[0]), rec["iterations_per_chain"], rec["diagnostics"]["converged"]))
    print("| garrt-fit | GraspDensity.fit | python3 (import, loadtxt, fit, save) | fit / garrt-fit | whole / garrt-fit |")
    print("|---|---|---|---|---|")
    print("| %.3f s | %.3f s | %.3f s | %+.1f %% | %+.1f %% |" % (
        med["cli"], med["py-fit"], med["py-all"], 100 * (med["py-fit"] / med["cli"] - 1),
        100 * (med["py-all"] / med["cli"] - 1)))


if __name__ == "__main__":
    main()
