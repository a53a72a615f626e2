#!/usr/bin/python3
"""Two garrt-fit binaries' split-merge samplers on the same inputs, in one run (docs/benchmarks.md,
"Tried and not landed: move slots and neighbour merge partners").

For every input, seed and binary (alternated): one garrt-fit run of a FIXED number of iterations
per chain (`--iterations N`, 4 chains, the binary's default moves unless --extra says otherwise)
with --trace; from the trace (bench/fit_mixing.py's R-hat and ESS, which match garrt-fit's):
  - K changes: how often each chain's K changed from one iteration to the next (mean of chains),
    and per second of sampling;
  - bulk ESS of K and of the log-posterior over the second half, per second of sampling;
  - split-R-hat of K and log-posterior over the second half;
  - the spread of the chains' mean log-posteriors over the second half (max - min);
  - the wall time (fit.wall_time_s).

Inputs (--inputs, comma-separated): validation, op, oo, opo (500 poses of data/synthetic/SPEC.json,
garrt-sample seeds 1-4 as bench/fit_defaults.py), mug and rich (the mug's maps at --min-quality 0.7
--min-weight 0.01), box (data/objects/box/graspmap.csv, the same options), opo20k (20,000 OPO
poses, garrt-sample seed 4).

  /usr/bin/python3 bench/fit_moves.py --old-binary OLD/garrt-fit [--fit build/tools/garrt-fit]
      [--inputs ...] [--seeds 1,2] [--iterations 2000] [--extra "ARGS"]
"""
import argparse
import importlib.util
import json
import os
import subprocess

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("GARRT_BUILD_DIR", os.path.join(ROOT, "build"))
OUT = os.path.join(ROOT, "out", "bench", "moves")
MAP_ARGS = ["--min-quality", "0.7", "--min-weight", "0.01"]

_spec = importlib.util.spec_from_file_location("fit_mixing", os.path.join(ROOT, "bench", "fit_mixing.py"))
mixing = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(mixing)


def inputs(names, sample_bin):
    synthetic = {"validation": 1, "op": 2, "oo": 3, "opo": 4}
    maps = {"mug": "mug/graspmap.csv", "rich": "mug/graspmap_rich.csv", "box": "box/graspmap.csv"}
    for name in names:
        if name in synthetic or name == "opo20k":
            spec, n, seed = ("opo", 20000, 4) if name == "opo20k" else (name, 500, synthetic[name])
            data = os.path.join(OUT, "%s.csv" % name)
            subprocess.run([sample_bin, os.path.join(ROOT, "data", "synthetic", spec + ".json"), "-n", str(n), "--seed",
                            str(seed), "-q", "-o", data], check=True)
            yield name, data, []
        elif name in maps:
            yield name, os.path.join(ROOT, "data", "objects", maps[name]), MAP_ARGS
        else:
            raise SystemExit("unknown input %s (choices: %s)" % (name, ", ".join(list(synthetic) + ["opo20k"] + list(maps))))


def measure(binary, tag, name, data, args, seed, iterations, extra):
    stem = os.path.join(OUT, "%s-%s-%d" % (name, tag, seed))
    cmd = [binary, data, "-o", stem + ".json", "--trace", stem + ".csv", "-q", "--seed", str(seed), "--iterations",
           str(iterations)] + args + extra
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit("%s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr))
    with open(stem + ".json") as f:
        wall = json.load(f)["fit"]["wall_time_s"]
    tr = mixing.Trace(stem + ".csv")
    half = tr.iterations // 2
    rhat, ess = mixing.diagnostics(tr, half, tr.iterations)
    secs = tr.seconds_at(tr.iterations)
    k = tr.cols["k"]
    changes = float(np.mean(np.sum(k[:, 1:] != k[:, :-1], axis=1)))
    lp = tr.cols["log_posterior"][:, half:].mean(axis=1)
    return {"changes": changes, "changes_s": changes / secs, "ess_k_s": ess["k"] / secs,
            "ess_lp_s": ess["log_posterior"] / secs, "rhat_k": rhat["k"], "rhat_lp": rhat["log_posterior"],
            "lp_spread": float(lp.max() - lp.min()), "k_end": "/".join(str(int(v)) for v in k[:, -1]), "wall": wall}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fit", default=os.path.join(BUILD, "tools", "garrt-fit"))
    ap.add_argument("--old-binary", required=True)
    ap.add_argument("--sample", default=os.path.join(BUILD, "tools", "garrt-sample"))
    ap.add_argument("--inputs", default="validation,op,oo,opo,mug,rich,box,opo20k")
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--iterations", type=int, default=2000)
    ap.add_argument("--extra", default="", help="arguments appended to every garrt-fit call")
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    extra = a.extra.split()
    print("| input | seed | binary | K changes per chain | K changes/s | ESS(K)/s | ESS(log-post)/s | "
          "R̂ K / log-post | log-post spread | K at the end | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, data, args in inputs(a.inputs.split(","), a.sample):
        for seed in (int(s) for s in a.seeds.split(",")):
            for tag, binary in (("old", a.old_binary), ("new", a.fit)):
                r = measure(binary, tag, name, data, args, seed, a.iterations, extra)
                print("| %s | %d | %s | %.0f | %.1f | %.1f | %.1f | %s / %s | %.0f | %s | %.1f |" % (
                    name, seed, tag, r["changes"], r["changes_s"], r["ess_k_s"], r["ess_lp_s"],
                    mixing.fmt_rhat(r["rhat_k"]), mixing.fmt_rhat(r["rhat_lp"]), r["lp_spread"], r["k_end"],
                    r["wall"]), flush=True)


if __name__ == "__main__":
    main()
