#!/usr/bin/python3
"""Every shipped input fitted by garrt-fit with its defaults (docs/benchmarks.md, "Every shipped input").

Inputs: 500 poses of each synthetic spec (garrt-sample, seeds as scripts/validate.py: validation 1,
op 2, oo 3, opo 4); the mug's standard and rich graspability maps at --min-quality 0.7; each group of
the bundled stroke cohort (the accepted trials' wrist poses that garrt-stroke writes to trials.csv,
fitted by garrt-stroke itself with its defaults); with --mesh-maps also the box's and the duck's maps
(data/objects/box, data/objects/duck) at --min-quality 0.7, which do not meet the stopping rule (each
runs to the cap of 20,000 iterations: minutes). Prints one Markdown row per fit: n, K, iterations per
chain, R-hat and bulk ESS of K / log-posterior / alpha, converged, wall time, exit status.

Run after scripts/build:
  /usr/bin/python3 bench/fit_defaults.py [--fit build/tools/garrt-fit] [--extra "ARGS"] [--stroke-extra "ARGS"]
      [--mesh-maps]
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("GARRT_BUILD_DIR", os.path.join(ROOT, "build"))
OUT = os.path.join(ROOT, "out", "bench", "defaults")
SEEDS = {"validation": 1, "op": 2, "oo": 3, "opo": 4}


def fit(tool, data, out, extra):
    t0 = time.time()
    p = subprocess.run([tool, data, "-o", out, "-q"] + extra, capture_output=True, text=True)
    secs = time.time() - t0
    if p.returncode not in (0, 1):
        raise SystemExit("%s failed (%d): %s" % (data, p.returncode, p.stderr))
    with open(out) as f:
        return json.load(f)["fit"], secs, p.returncode


def row(name, rec, secs, rc):
    d = rec["diagnostics"]
    f = lambda q: "%.3f / %.3f / %.3f" % tuple(q[k] for k in ("k", "log_posterior", "alpha"))
    g = lambda q: "%.0f / %.0f / %.0f" % tuple(q[k] for k in ("k", "log_posterior", "alpha"))
    return "| %s | %d | %d | %d | %s | %s | %s | %.1f | %d |" % (
        name, rec["n"], rec["summary"]["components"], rec["iterations_per_chain"], f(d["rhat"]), g(d["ess"]),
        "yes" if d["converged"] else "**no**", secs, rc)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fit", default=os.path.join(BUILD, "tools", "garrt-fit"))
    ap.add_argument("--sample", default=os.path.join(BUILD, "tools", "garrt-sample"))
    ap.add_argument("--stroke", default=os.path.join(BUILD, "tools", "garrt-stroke"))
    ap.add_argument("--extra", default="", help="more garrt-fit arguments, e.g. \"--moves split-merge-peel\"")
    ap.add_argument("--stroke-extra", default="", help="more garrt-stroke arguments")
    ap.add_argument("--mesh-maps", action="store_true", help="also the box's and the duck's maps (minutes)")
    a = ap.parse_args()
    extra = shlex.split(a.extra)
    os.makedirs(OUT, exist_ok=True)
    print("| input | n | K | iterations/chain | R̂ K / log-post / α | ESS K / log-post / α | converged | time (s) | exit |")
    print("|---|---|---|---|---|---|---|---|---|")
    for spec, seed in SEEDS.items():
        data = os.path.join(OUT, spec + ".csv")
        subprocess.run([a.sample, os.path.join(ROOT, "data", "synthetic", spec + ".json"), "-n", "500", "--seed",
                        str(seed), "-q", "-o", data], check=True)
        print(row("%s (500, seed %d)" % (spec, seed), *fit(a.fit, data, os.path.join(OUT, spec + ".json"), extra)),
              flush=True)
    for m in ("graspmap", "graspmap_rich"):
        data = os.path.join(ROOT, "data", "objects", "mug", m + ".csv")
        print(row("mug %s, --min-quality 0.7" % m,
                  *fit(a.fit, data, os.path.join(OUT, m + ".json"), ["--min-quality", "0.7"] + extra)), flush=True)
    for obj in ("box", "duck") if a.mesh_maps else ():
        data = os.path.join(ROOT, "data", "objects", obj, "graspmap.csv")
        print(row("%s graspmap, --min-quality 0.7" % obj,
                  *fit(a.fit, data, os.path.join(OUT, obj + ".json"), ["--min-quality", "0.7"] + extra)), flush=True)
    # The stroke groups, as garrt-stroke fits them (its defaults: seed 1, auto, the default kappa prior).
    rep = os.path.join(OUT, "stroke")
    t0 = time.time()
    p = subprocess.run([a.stroke, os.path.join(ROOT, "data", "recordings", "recordings.csv"), "--targets",
                        os.path.join(ROOT, "data", "recordings", "targets.csv"), "-o", rep] + shlex.split(a.stroke_extra),
                       capture_output=True,
                       text=True)
    secs = time.time() - t0
    for line in p.stderr.splitlines():
        m = re.match(r"\s+(\w+): (\d+) poses, K = (\d+), (\d+) iterations( \(not converged\))?", line)
        if m:
            print("| stroke cohort, group %s (garrt-stroke defaults) | %s | %s | %s | | | %s | %.1f (whole run) | %d |" % (
                m.group(1), m.group(2), m.group(3), m.group(4), "**no**" if m.group(5) else "yes", secs, p.returncode))


if __name__ == "__main__":
    main()
