#!/usr/bin/python3
"""Whole-run benchmarks of garrt-fit (docs/benchmarks.md, section "garrt-fit").

1. 1,500 poses of the validation spec, 15,000 iterations, one chain (the thesis's run length).
2. 100,000 poses with the default settings: wall time and peak memory (GNU time's max RSS).
3. 20,000 poses (OPO spec): garrt-fit defaults against scikit-learn's BayesianGaussianMixture on
   positions + quaternion (7-D), in the same run: wall time and ARI against the true labels.

Each timing is the median of `--repeat` runs (default 3). Run after scripts/build:
  /usr/bin/python3 bench/fit_runs.py [--repeat 3] [--skip-large]
"""
import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import time

import numpy as np
from sklearn.metrics import adjusted_rand_score
from sklearn.mixture import BayesianGaussianMixture

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("GARRT_BUILD_DIR", os.path.join(ROOT, "build"))
SAMPLE = os.path.join(BUILD, "tools", "garrt-sample")
FIT = os.path.join(BUILD, "tools", "garrt-fit")
OUT = os.path.join(ROOT, "out", "bench")


def sample(spec, n, seed):
    path = os.path.join(OUT, "%s-%d.csv" % (spec, n))
    subprocess.run([SAMPLE, os.path.join(ROOT, "data", "synthetic", spec + ".json"), "-n", str(n), "--seed", str(seed),
                    "-q", "-o", path], check=True)
    return path


def timed_fit(args):
    t0 = time.time()
    p = subprocess.run(["/usr/bin/time", "-v", FIT] + args + ["-q"], capture_output=True, text=True)
    secs = time.time() - t0
    if p.returncode not in (0, 1):
        raise SystemExit(p.stderr)
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1))
    return secs, rss / 1024.0


def labels_of(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return np.array([[float(v) for v in r[:7]] for r in rows[1:]]), [int(r[7]) for r in rows[1:]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--skip-large", action="store_true")
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    d1500 = sample("validation", 1500, 1)
    t = [timed_fit([d1500, "-o", os.path.join(OUT, "f1500.json"), "--iterations", "15000", "--chains", "1",
                    "--threads", "1"])[0] for _ in range(a.repeat)]
    print("1500 poses, 15000 iterations, 1 chain: median %.2f s (runs: %s)" % (statistics.median(t), ", ".join("%.2f" % x for x in t)))
    if not a.skip_large:
        d100k = sample("validation", 100000, 2)
        secs, rss = timed_fit([d100k, "-o", os.path.join(OUT, "f100k.json")])
        with open(os.path.join(OUT, "f100k.json")) as f:
            rec = json.load(f)["fit"]
        print("100000 poses, defaults: %.1f s, peak RSS %.0f MiB, %d iterations/chain, K = %d" % (
            secs, rss, rec["iterations_per_chain"], rec["summary"]["components"]))
    d20k = sample("opo", 20000, 3)
    x, truth = labels_of(d20k)
    g_t, s_t, g_ari, s_ari = [], [], [], []
    for r in range(a.repeat):
        assign = os.path.join(OUT, "a20k.csv")
        secs, _ = timed_fit([d20k, "-o", os.path.join(OUT, "f20k.json"), "--assignments", assign])
        g_t.append(secs)
        with open(assign) as f:
            rows = list(csv.reader(f))
        ci = rows[0].index("cluster")
        g_ari.append(adjusted_rand_score(truth, [int(r[ci]) for r in rows[1:]]))
        t0 = time.time()
        bgm = BayesianGaussianMixture(n_components=10, weight_concentration_prior_type="dirichlet_process",
                                      max_iter=1000, random_state=r).fit(x)
        s_t.append(time.time() - t0)
        s_ari.append(adjusted_rand_score(truth, bgm.predict(x)))
        print("  run %d: garrt-fit %.1f s ARI %.3f | sklearn 7-D %.1f s ARI %.3f (K %d)" % (
            r, g_t[-1], g_ari[-1], s_t[-1], s_ari[-1], int(np.sum(bgm.weights_ >= 0.05))), flush=True)
    print("20000 poses (OPO): garrt-fit median %.1f s, ARI %.3f; sklearn BayesianGaussianMixture 7-D median %.1f s, ARI %.3f" % (
        statistics.median(g_t), statistics.median(g_ari), statistics.median(s_t), statistics.median(s_ari)))


if __name__ == "__main__":
    main()
