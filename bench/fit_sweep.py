#!/usr/bin/python3
"""garrt-fit with its defaults on inputs we do not ship (docs/benchmarks.md, "Inputs we do not ship").

For every synthetic spec (data/synthetic/SPEC.json), size n and garrt-sample seed: draw n poses,
fit them with garrt-fit's defaults (nothing but -o, -q and --extra; `--iterations auto`, 4 chains, both
threads), and report the exit status, fit.diagnostics.converged, the iterations per chain, K, the
adjusted Rand index of the fitted density's assignments against the generating components and the
wall time. The data never come from the seeds the shipped tables use (1-4).

  /usr/bin/python3 bench/fit_sweep.py [--specs validation,op,oo,opo] [--sizes 100,300,1000,3000,10000]
      [--seeds 11,12] [--fit build/tools/garrt-fit] [--sample build/tools/garrt-sample] [--extra "ARGS"]
"""
import argparse
import csv
import json
import os
import subprocess
import time

from sklearn.metrics import adjusted_rand_score

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("GARRT_BUILD_DIR", os.path.join(ROOT, "build"))
OUT = os.path.join(ROOT, "out", "bench", "sweep")


def labels(path, column):
    with open(path) as f:
        return [int(r[column]) for r in csv.DictReader(f)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--specs", default="validation,op,oo,opo")
    ap.add_argument("--sizes", default="100,300,1000,3000,10000")
    ap.add_argument("--seeds", default="11,12")
    ap.add_argument("--fit", default=os.path.join(BUILD, "tools", "garrt-fit"))
    ap.add_argument("--sample", default=os.path.join(BUILD, "tools", "garrt-sample"))
    ap.add_argument("--extra", default="", help='more garrt-fit arguments, e.g. "--singletons"')
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    print("| spec | n | seed | exit | converged | iterations/chain | K | ARI | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for spec in a.specs.split(","):
        for n in (int(v) for v in a.sizes.split(",")):
            for seed in (int(v) for v in a.seeds.split(",")):
                stem = os.path.join(OUT, "%s-%d-%d" % (spec, n, seed))
                subprocess.run([a.sample, os.path.join(ROOT, "data", "synthetic", spec + ".json"), "-n", str(n),
                                "--seed", str(seed), "-q", "-o", stem + ".csv"], check=True)
                t0 = time.time()
                p = subprocess.run([a.fit, stem + ".csv", "-o", stem + ".json", "-q", "--assignments",
                                    stem + "-assign.csv"] + a.extra.split(), capture_output=True, text=True)
                wall = time.time() - t0
                if p.returncode not in (0, 1):
                    raise SystemExit("garrt-fit failed on %s (%d): %s" % (stem, p.returncode, p.stderr))
                with open(stem + ".json") as f:
                    d = json.load(f)
                fit = d["fit"]
                ari = adjusted_rand_score(labels(stem + ".csv", "component"), labels(stem + "-assign.csv", "cluster"))
                print("| %s | %d | %d | %d | %s | %d | %d | %.3f | %.1f |" % (
                    spec, n, seed, p.returncode, "yes" if fit["diagnostics"]["converged"] else "**no**",
                    fit["iterations_per_chain"], len(d["components"]), ari, wall), flush=True)


if __name__ == "__main__":
    main()
