#!/usr/bin/python3
"""garrt-fit on one planar grasp family, with and without broad peels (docs/benchmarks.md, "Broad peels").

The input: the grasps of data/objects/box/graspmap.csv of quality >= 0.7 whose TCP lies on the
mid-plane x = 0 (|x| < 1e-9 cm; 794 of the 1,884), the ±x faces' grasp family — anywhere on the face,
at every roll. Each variant is fitted with garrt-fit's defaults plus --extra; the script prints one
Markdown row per variant: exit status, converged, iterations per chain, K of the density, R-hat of K /
log-posterior, and each chain's mean K and mean log-posterior over the second half of its trace.

  /usr/bin/python3 bench/fit_planar.py [--fit build/tools/garrt-fit] [--max-iterations 20000]
"""
import argparse
import csv
import json
import os
import shlex
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("GARRT_BUILD_DIR", os.path.join(ROOT, "build"))
OUT = os.path.join(ROOT, "out", "bench", "planar")


def mid_plane_grasps(path):
    with open(os.path.join(ROOT, "data", "objects", "box", "graspmap.csv")) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    keep = [r for r in rows if float(r["quality"]) >= 0.7 and abs(float(r["x"])) < 1e-9]
    with open(path, "w") as f:
        f.write("x,y,z,qw,qx,qy,qz\n")
        for r in keep:
            f.write(",".join(r[k] for k in ("x", "y", "z", "qw", "qx", "qy", "qz")) + "\n")
    return len(keep)


def chain_means(trace):
    with open(trace) as f:
        rows = list(csv.DictReader(f))
    chains = sorted({int(r["chain"]) for r in rows})
    out = []
    for c in chains:
        mine = [r for r in rows if int(r["chain"]) == c]
        half = mine[len(mine) // 2:]
        out.append((sum(int(r["k"]) for r in half) / len(half),
                    sum(float(r["log_posterior"]) for r in half) / len(half)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fit", default=os.path.join(BUILD, "tools", "garrt-fit"))
    ap.add_argument("--max-iterations", type=int, default=20000)
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    data = os.path.join(OUT, "box_mid_plane.csv")
    n = mid_plane_grasps(data)
    print("%d poses (%s)\n" % (n, data))
    print("| variant | exit | converged | iterations/chain | K | R̂ K / log-post | per chain: mean K, mean log-posterior (second half) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for name, extra in (("defaults", ""), ("--no-broad-peels", "--no-broad-peels"),
                        ("--moves split-merge-peel", "--moves split-merge-peel")):
        out = os.path.join(OUT, "fit-%s.json" % name.strip("-").replace(" ", "_"))
        trace = out.replace(".json", "-trace.csv")
        t0 = time.time()
        p = subprocess.run([a.fit, data, "-o", out, "-q", "--trace", trace, "--max-iterations",
                            str(a.max_iterations)] + shlex.split(extra), capture_output=True, text=True)
        secs = time.time() - t0
        if p.returncode not in (0, 1):
            raise SystemExit("%s: exit %d: %s" % (name, p.returncode, p.stderr))
        with open(out) as f:
            doc = json.load(f)
        rec = doc["fit"]
        rhat = rec["diagnostics"]["rhat"]
        means = "; ".join("%.1f, %.0f" % m for m in chain_means(trace))
        print("| %s | %d | %s | %d | %d | %.3f / %.3f | %s | %.1f |" % (
            name, p.returncode, "yes" if rec["diagnostics"]["converged"] else "no", rec["iterations_per_chain"],
            len(doc["components"]), rhat["k"], rhat["log_posterior"], means, secs))


if __name__ == "__main__":
    main()
