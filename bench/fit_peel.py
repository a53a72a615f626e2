#!/usr/bin/python3
"""--moves split-merge against --moves split-merge-peel on maps of continuous grasp families
(docs/benchmarks.md, "Peel moves").

For each input and move set: garrt-fit with its defaults but `--max-iterations N` (and the mug's
--min-quality 0.7 --min-weight 0.01), a trace, then per chain the K and log-posterior at the end and
the mean log-posterior over the second half; R-hat of K / log-posterior / alpha, the moves accepted,
the wall time. Inputs: the box's and the duck's maps (data/objects/*/graspmap.csv) and 20,000 OPO
poses (garrt-sample seed 4, the case docs/benchmarks.md shows not stopping).

Run after scripts/build:
  /usr/bin/python3 bench/fit_peel.py [--iterations 3000] [--seeds 1,2] [--inputs box,duck,opo20k]
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("GARRT_BUILD_DIR", os.path.join(ROOT, "build"))
OUT = os.path.join(ROOT, "out", "bench", "peel")
MAP_ARGS = ["--min-quality", "0.7", "--min-weight", "0.01"]


def inputs(names, tools):
    for name in names:
        if name in ("box", "duck"):
            yield name, os.path.join(ROOT, "data", "objects", name, "graspmap.csv"), MAP_ARGS
        elif name == "opo20k":
            data = os.path.join(OUT, "opo20k.csv")
            subprocess.run([os.path.join(tools, "garrt-sample"), os.path.join(ROOT, "data", "synthetic", "opo.json"),
                            "-n", "20000", "--seed", "4", "-q", "-o", data], check=True)
            yield name, data, []
        else:
            raise SystemExit("unknown input " + name)


def run(tools, data, args, moves, seed, iterations):
    stem = os.path.join(OUT, "%s-%s-%d" % (os.path.basename(os.path.dirname(data)) or "data", moves, seed))
    cmd = [os.path.join(tools, "garrt-fit"), data, "-o", stem + ".json", "--trace", stem + ".csv", "-q", "--seed",
           str(seed), "--moves", moves, "--max-iterations", str(iterations)] + args
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    secs = time.time() - t0
    if p.returncode not in (0, 1):
        raise SystemExit("garrt-fit failed (%d): %s" % (p.returncode, p.stderr))
    with open(stem + ".json") as f:
        fit = json.load(f)["fit"]
    chains = {}
    with open(stem + ".csv") as f:
        for r in csv.DictReader(f):
            chains.setdefault(int(r["chain"]), []).append((int(r["k"]), float(r["log_posterior"])))
    return fit, chains, secs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tools", default=os.path.join(BUILD, "tools"))
    ap.add_argument("--iterations", type=int, default=3000)
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--inputs", default="box,duck,opo20k")
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    print("| input | moves | seed | iterations/chain | converged | K at the end, per chain | log-posterior, mean over "
          "the second half, per chain | R̂ K / log-post / α | splits (peels) accepted | time (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, data, args in inputs(a.inputs.split(","), a.tools):
        for seed in (int(s) for s in a.seeds.split(",")):
            for moves in ("split-merge", "split-merge-peel"):
                fit, chains, secs = run(a.tools, data, args, moves, seed, a.iterations)
                ks = " / ".join(str(v[-1][0]) for _, v in sorted(chains.items()))
                lp = " / ".join("%.0f" % statistics.mean(x[1] for x in v[len(v) // 2:]) for _, v in sorted(chains.items()))
                r = fit["diagnostics"]["rhat"]
                m = fit["moves"]
                acc = "%d + %d" % (m["splits_accepted"], m["merges_accepted"])
                if "peel_splits_accepted" in m:
                    acc += " (%d + %d)" % (m["peel_splits_accepted"], m["peel_merges_accepted"])
                print("| %s | %s | %d | %d | %s | %s | %s | %.3f / %.3f / %.3f | %s | %.1f |" % (
                    name, moves, seed, fit["iterations_per_chain"], "yes" if fit["diagnostics"]["converged"] else "no",
                    ks, lp, r["k"], r["log_posterior"], r["alpha"], acc, secs), flush=True)


if __name__ == "__main__":
    main()
