#!/usr/bin/python3
"""garrt-fit with its defaults on degenerate and structureless inputs (docs/benchmarks.md,
"Degenerate and structureless inputs").

Every input is synthetic, drawn here with numpy (seed 11): a handful of poses, repeated positions
or orientations, points on a line, a plane or a grid, extreme scales and offsets, and data with no
cluster structure at all (uniform orientations, a uniform cube). Each is fitted with garrt-fit's
defaults (nothing but -o, -q, --seed and --extra) for every fit seed; the table gives the exit
status per seed (0 converged, 1 not converged within the cap or another failure, 2 refused), K,
the iterations per chain and the wall time of the first seed, and any message that is not the
ordinary "did not converge" warning.

  /usr/bin/python3 bench/fit_hostile.py [--seeds 1,2] [--only "NAME;..."] [--fit build/tools/garrt-fit]
      [--extra "ARGS"]
"""
import argparse
import json
import os
import subprocess
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("GARRT_BUILD_DIR", os.path.join(ROOT, "build"))
OUT = os.path.join(ROOT, "out", "bench", "hostile")


def inputs():
    rng = np.random.default_rng(11)

    def quats(n):
        q = rng.normal(size=(n, 4))
        return q / np.linalg.norm(q, axis=1)[:, None]

    def near(m, spread, n):
        q = m + spread * rng.normal(size=(n, 4))
        return q / np.linalg.norm(q, axis=1)[:, None]

    def clusters(k, n, sep=20.0, sd=1.0, spread=0.07):
        ys, qs = [], []
        for _ in range(k):
            ys.append(rng.normal(0, sep, 3) + rng.normal(0, sd, (n, 3)))
            qs.append(near(quats(1)[0], spread, n))
        return np.vstack(ys), np.vstack(qs)

    cases = {}
    for n in (2, 3, 6, 10):
        cases[f"{n} random poses"] = (rng.normal(size=(n, 3)), quats(n))
    one = quats(1)
    cases["1,000 identical poses"] = (np.tile(rng.normal(size=(1, 3)), (1000, 1)), np.tile(one, (1000, 1)))
    cases["50 orientations at one position"] = (np.full((50, 3), 3.0), quats(50))
    cases["2 poses at one position"] = (np.zeros((2, 3)), quats(2))
    t = rng.normal(size=(300, 1))
    cases["300 collinear positions"] = (np.hstack([t, 2 * t, -t]), near(quats(1)[0], 0.05, 300))
    cases["10 collinear poses, one orientation"] = (np.outer(np.linspace(0, 1, 10), [1, 2, 3]), np.tile(one, (10, 1)))
    p = rng.normal(size=(200, 2))
    cases["200 coplanar positions"] = (np.column_stack([p, np.zeros(200)]) + 5.0, near(quats(1)[0], 0.05, 200))
    p = rng.normal(size=(1000, 2))
    cases["1,000 coplanar poses, one orientation"] = (np.column_stack([p, np.zeros(1000)]), np.tile(one, (1000, 1)))
    g = np.array(np.meshgrid(range(5), range(5), range(5))).reshape(3, -1).T.astype(float)
    cases["5x5x5 grid, one orientation"] = (g, np.tile(one, (125, 1)))
    y, q = clusters(3, 100)
    cases["3 clusters x 1e4"] = (y * 1e4, q)
    cases["3 clusters x 1e-4"] = (y * 1e-4, q)
    cases["3 clusters + 1e6"] = (y + 1e6, q)
    y, q = clusters(3, 200, spread=0.005)
    cases["3 clusters, kappa ~ 5e4"] = (y, q)
    y, q = clusters(30, 40, sep=50.0)
    cases["30 clusters x 40"] = (y, q)
    y, q = clusters(2, 300, sep=1.5)
    cases["2 overlapping clusters"] = (y, q)
    cases["500 uniform orientations"] = (rng.normal(size=(500, 3)), quats(500))
    cases["1,000 uniform in a cube"] = (rng.uniform(-10, 10, (1000, 3)), quats(1000))
    return cases


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--only", default="", help="input names separated by semicolons (default: all)")
    ap.add_argument("--fit", default=os.path.join(BUILD, "tools", "garrt-fit"))
    ap.add_argument("--extra", default="", help="more garrt-fit arguments")
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    only = [s for s in a.only.split(";") if s]
    print("| input | n | exit per seed | K | iterations/chain | time (s) | message |")
    print("|---|---|---|---|---|---|---|")
    for i, (name, (y, q)) in enumerate(inputs().items()):
        if only and name not in only:
            continue
        csv_path = os.path.join(OUT, f"input{i}.csv")
        np.savetxt(csv_path, np.hstack([y, q]), delimiter=",", header="x,y,z,qw,qx,qy,qz", comments="", fmt="%.17g")
        codes, first, messages = [], None, set()
        for s in a.seeds.split(","):
            out = os.path.join(OUT, f"input{i}-seed{s}.json")
            if os.path.exists(out):
                os.remove(out)
            t0 = time.time()
            r = subprocess.run([a.fit, csv_path, "-o", out, "-q", "--seed", s] + a.extra.split(),
                               capture_output=True, text=True)
            wall = time.time() - t0
            codes.append(str(r.returncode))
            for line in r.stderr.strip().splitlines():
                if "did not converge" not in line:
                    messages.add(line[:160])
            if first is None:
                first = (out, wall)
        k = iters = ""
        if os.path.exists(first[0]):
            with open(first[0]) as f:
                d = json.load(f)
            k = len(d["components"])
            iters = d["fit"].get("iterations_per_chain", "")
        msg = "; ".join(sorted(messages)).replace("|", "/")
        print(f"| {name} | {len(y)} | {' '.join(codes)} | {k} | {iters} | {first[1]:.1f} | {msg} |", flush=True)


if __name__ == "__main__":
    main()
