#!/usr/bin/python3
"""Validation of garrt-fit against the thesis (Duani 2017, ch. 3, Tables 2-7), regenerating
docs/validation.md and its figures.

For each of the four synthetic data sets of Appendix 1 (data/synthetic/*.json) it draws 500 poses
with garrt-sample (fixed seeds), fits them with garrt-fit (default settings unless stated: auto
iterations, 4 chains, antipodal vMF) in the thesis's modes and with both combination rules, and
compares the fits with the ground truth: position-mean error, orientation-mean error (4-vector
angle and rotation angle), weight error, kappa ratio, K and the adjusted Rand index against the
true labels. In the same run it fits scikit-learn's BayesianGaussianMixture (Dirichlet process,
10 components) to the positions alone and to positions + quaternion coordinates (7-D).

Run (after scripts/build):  /usr/bin/python3 scripts/validate.py
Needs Debian's python3-numpy, python3-scipy, python3-sklearn, python3-matplotlib.
"""
import csv
import json
import os
import subprocess
import sys
import time

import numpy as np
from scipy.optimize import linear_sum_assignment
from sklearn.metrics import adjusted_rand_score
from sklearn.mixture import BayesianGaussianMixture

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("GARRT_BUILD_DIR", os.path.join(ROOT, "build"))
SAMPLE = os.path.join(BUILD, "tools", "garrt-sample")
FIT = os.path.join(BUILD, "tools", "garrt-fit")
OUT = os.path.join(ROOT, "out", "validation")
IMG = os.path.join(ROOT, "docs", "img", "validation")
N = 500
SEEDS = {"validation": 1, "op": 2, "oo": 3, "opo": 4}
TITLES = {"validation": "Validation set (Table A.1): distinct position and orientation",
          "op": "OP (Table A.2): overlap in position", "oo": "OO (Table A.3): overlap in orientation",
          "opo": "OPO (Table A.4): overlap in position and orientation"}

# The thesis's own results (ch. 3 text and Tables 2-7): position-mean error (cm), orientation-mean
# error (deg, the 4-vector angle), weights, kappa of the fitted clusters, K.
THESIS = {
    ("validation", "position"): dict(pos="0.57 ± 0.01", ori="0.65 ± 0.14", w="0.33, 0.338, 0.332", kappa="107.9, 100.8, 94.4", k="3"),
    ("validation", "orientation"): dict(pos="0.21 ± 0.13", ori="0.81 ± 0.41", w="0.338, 0.33, 0.332", kappa="118.4, 74.1, 81.1", k="3"),
    ("validation", "joint"): dict(pos="0.27 ± 0.09", ori="0.89 ± 0.24", w="0.338, 0.332, 0.33", kappa="98.8, 108.3, 101.6", k="3"),
    ("op", "joint"): dict(pos="0.66 ± 0.23", ori="3.24 ± 1.9", w="0.322, 0.39, 0.288", kappa="45.2, 42.2, 49.7", k="3"),
    ("oo", "joint"): dict(pos="0.19 ± 0.04", ori="2.62 ± 1.88", w="0.348, 0.364, 0.288", kappa="31.3, 30.1, 28.4", k="3"),
    ("opo", "joint"): dict(pos="2.62 ± 2.36", ori="2.08 ± 0.97 (two clusters), 78 (third)", w="0.41, 0.13, 0.46", kappa="—", k="2-3 (unstable)"),
}


def run(cmd):
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in (0, 1):
        sys.exit("failed: %s\n%s" % (" ".join(cmd), p.stderr))
    return time.time() - t0, p


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return rows[0], rows[1:]


def truth(name):
    with open(os.path.join(ROOT, "data", "synthetic", name + ".json")) as f:
        d = json.load(f)
    w = np.array([c["weight"] for c in d["components"]])
    comps = []
    for c, wi in zip(d["components"], w / w.sum()):
        q = np.array(c["orientation"]["mean"], float)
        comps.append(dict(weight=wi, mean=np.array(c["position"]["mean"], float),
                          cov=np.array(c["position"]["covariance"], float), q=q / np.linalg.norm(q),
                          kappa=c["orientation"]["kappa"]))
    return comps


def fitted(path):
    with open(path) as f:
        d = json.load(f)
    comps = [dict(weight=c["weight"], mean=np.array(c["position"]["mean"]), cov=np.array(c["position"]["covariance"]),
                  q=np.array(c["orientation"]["mean"]), kappa=c["orientation"]["kappa"]) for c in d["components"]]
    return comps, d["fit"]


def angle4(a, b):
    """4-vector angle between orientations, sign-insensitive (q = -q), degrees."""
    return np.degrees(np.arccos(min(1.0, abs(float(np.dot(a, b))))))


def evaluate(true_c, fit_c, labels, fit_labels):
    """Match fitted to true clusters by maximum label overlap (Hungarian), then the errors."""
    k = len(fit_c)
    table = np.zeros((3, max(k, 1)))
    for t, f in zip(labels, fit_labels):
        if f >= 0:
            table[t, f] += 1
    r, c = linear_sum_assignment(-table)
    pos, ori, rot, werr, kr = [], [], [], [], []
    for i, j in zip(r, c):
        if j >= k:
            continue
        a, b = true_c[i], fit_c[j]
        pos.append(np.linalg.norm(a["mean"] - b["mean"]))
        ori.append(angle4(a["q"], b["q"]))
        rot.append(2 * angle4(a["q"], b["q"]))
        werr.append(abs(a["weight"] - b["weight"]))
        kr.append(b["kappa"] / a["kappa"])
    return dict(pairs=list(zip(r, c)), pos=np.array(pos), ori=np.array(ori), rot=np.array(rot), w=np.array(werr),
                kr=np.array(kr))


def ms(x, fmt="%.2f"):
    return (fmt + " ± " + fmt) % (np.mean(x), np.std(x)) if len(x) else "—"


def figure(name, data_csv, assign_csv, trace_csv, density_json, png):
    _, rows = read_csv(trace_csv)
    tr = np.array([[float(v) for v in r] for r in rows])
    hdr, arows = read_csv(assign_csv)
    ci = hdr.index("cluster")
    xyz = np.array([[float(r[0]), float(r[1]), float(r[2])] for r in arows])
    q = np.array([[float(r[i]) for i in range(3, 7)] for r in arows])
    cl = np.array([int(r[ci]) for r in arows])
    comps, _ = fitted(density_json)
    fig = plt.figure(figsize=(15, 4.2))
    ax = fig.add_subplot(1, 4, 1)
    for c in np.unique(tr[:, 1]):
        sel = tr[:, 1] == c
        ax.plot(tr[sel, 0], tr[sel, 3] + 0.04 * c, lw=0.7, label="chain %d" % c)
    ax.set_xlabel("iteration"); ax.set_ylabel("K (kept by --min-weight auto)"); ax.set_title("K per chain"); ax.legend(fontsize=7)
    ax = fig.add_subplot(1, 4, 2)
    for c in np.unique(tr[:, 1]):
        sel = tr[:, 1] == c
        ax.plot(tr[sel, 0], tr[sel, 6], lw=0.7)
    lo = np.percentile(tr[:, 6], 2)
    ax.set_ylim(lo - 0.1 * abs(lo), tr[:, 6].max() + 0.02 * abs(lo))
    ax.set_xlabel("iteration"); ax.set_ylabel("log-posterior"); ax.set_title("log-posterior per chain")
    ax = fig.add_subplot(1, 4, 3, projection="3d")
    colors = plt.cm.tab10(np.arange(10))
    ax.scatter(xyz[:, 0], xyz[:, 1], xyz[:, 2], s=3, c=colors[cl % 10])
    u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:12j]
    sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], -1)
    for j, c in enumerate(comps):
        L = np.linalg.cholesky(c["cov"])
        e = sphere @ L.T + c["mean"]
        ax.plot_wireframe(e[..., 0], e[..., 1], e[..., 2], color=colors[j % 10], lw=0.3)
    ax.set_title("positions, 1-σ ellipsoids")
    ax = fig.add_subplot(1, 4, 4, projection="3d")
    # Rotation axis of each quaternion (sign-insensitive: w >= 0), on the unit sphere.
    qs = q * np.where(q[:, :1] < 0, -1, 1)
    ax_ = qs[:, 1:] / np.maximum(np.linalg.norm(qs[:, 1:], axis=1, keepdims=True), 1e-12)
    ax.scatter(ax_[:, 0], ax_[:, 1], ax_[:, 2], s=3, c=colors[cl % 10])
    for j, c in enumerate(comps):
        m = c["q"] * (1 if c["q"][0] >= 0 else -1)
        a = m[1:] / max(np.linalg.norm(m[1:]), 1e-12)
        ax.plot([0, a[0]], [0, a[1]], [0, a[2]], color="k", lw=1.5)
    ax.set_xlim(-1, 1); ax.set_ylim(-1, 1); ax.set_zlim(-1, 1)
    ax.set_title("quaternion axes, component means")
    fig.suptitle(TITLES[name] + " — garrt-fit, joint, product")
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)


def main():
    os.makedirs(OUT, exist_ok=True)
    os.makedirs(IMG, exist_ok=True)
    runs = [("validation", m, c) for m in ("position", "orientation", "joint") for c in ("product", "thesis")]
    runs += [(s, "joint", c) for s in ("op", "oo", "opo") for c in ("product", "thesis")]
    results = {}
    for name in SEEDS:
        data = os.path.join(OUT, name + ".csv")
        run([SAMPLE, os.path.join(ROOT, "data", "synthetic", name + ".json"), "-n", str(N), "--seed", str(SEEDS[name]),
             "-q", "-o", data])
    for name, mode, comb in runs:
        tag = "%s-%s-%s" % (name, mode, comb)
        data = os.path.join(OUT, name + ".csv")
        dens, assign, trace = (os.path.join(OUT, tag + s) for s in (".json", "-assign.csv", "-trace.csv"))
        secs, p = run([FIT, data, "-o", dens, "--mode", mode, "--combine", comb, "--seed", "1", "-q",
                       "--assignments", assign, "--trace", trace])
        hdr, rows = read_csv(assign)
        labels = [int(r[hdr.index("component")]) for r in rows]
        fl = [int(r[hdr.index("cluster")]) for r in rows]
        comps, rec = fitted(dens)
        ev = evaluate(truth(name), comps, labels, fl)
        results[(name, mode, comb)] = dict(ev=ev, comps=comps, rec=rec, secs=secs, ari=adjusted_rand_score(labels, fl),
                                           converged=p.returncode == 0)
        print("%-28s K=%d ARI=%.3f pos=%s ori=%s kappa ratio=%s  %.1fs" % (
            tag, len(comps), results[(name, mode, comb)]["ari"], ms(ev["pos"], "%.3f"), ms(ev["ori"]),
            ms(ev["kr"]), secs), flush=True)
        if mode == "joint" and comb == "product":
            figure(name, data, assign, trace, dens, os.path.join(IMG, name + ".png"))
    # scikit-learn, same data, same run.
    sk = {}
    for name in SEEDS:
        hdr, rows = read_csv(os.path.join(OUT, name + ".csv"))
        x = np.array([[float(v) for v in r[:7]] for r in rows])
        labels = [int(r[7]) for r in rows]
        for kind, cols in (("positions (3-D)", slice(0, 3)), ("positions + quaternion (7-D)", slice(0, 7))):
            t0 = time.time()
            bgm = BayesianGaussianMixture(n_components=10, weight_concentration_prior_type="dirichlet_process",
                                          max_iter=1000, random_state=0).fit(x[:, cols])
            secs = time.time() - t0
            pred = bgm.predict(x[:, cols])
            sk[(name, kind)] = dict(k=int(np.sum(bgm.weights_ >= 0.05)), ari=adjusted_rand_score(labels, pred), secs=secs)
    # Choice of the number of auxiliary components m (Neal 2000, algorithm 8): same data, default fit.
    mstudy = {}
    for m in (1, 2, 3, 5, 10):
        for name in SEEDS:
            dens = os.path.join(OUT, "m%d-%s.json" % (m, name))
            secs, p = run([FIT, os.path.join(OUT, name + ".csv"), "-o", dens, "--moves", "gibbs", "--auxiliary", str(m),
                           "--seed", "1", "-q"])
            hdr, rows = read_csv(os.path.join(OUT, name + ".csv"))
            comps, rec = fitted(dens)
            mstudy[(m, name)] = dict(k=len(comps), it=rec["iterations_per_chain"], secs=secs,
                                     ess=rec["diagnostics"]["ess"]["log_posterior"], conv=p.returncode == 0)
        print("m=%d done" % m, flush=True)
    write_report(results, sk, mstudy)


def write_report(results, sk, mstudy):
    L = []
    L.append("# Validation of garrt-fit against the thesis (ch. 3, Tables 2–7)\n")
    L.append("Generated by `/usr/bin/python3 scripts/validate.py` (after `scripts/build`); every number and figure "
             "below comes from that one run. Data: %d poses drawn by `garrt-sample` from each synthetic spec of "
             "`data/synthetic/` (thesis Appendix 1; seeds %s). Fits: `garrt-fit` with default settings — "
             "`--iterations auto` (4 chains, stop at split-R̂ < 1.01 and bulk ESS ≥ 100 for K, log-posterior and α), "
             "antipodal vMF, κ prior (a, b) = (1, 0.99), uniform prior of the mean orientations (`--mean-prior uniform`), summary `binder`, min-weight auto (the lightest components dropped while together they hold at most 5 %% of the poses, each under half the size-biased mean size and, unless of fewer than 13 points, under half the lightest kept) — in the mode and with the "
             "combination rule stated. The sampler is the default for each: split–merge for mode joint, combine product; "
             "the single-site Gibbs sampler (m = 3 auxiliary components) for the thesis's variants (docs/fitting.md). Errors are per true cluster after matching fitted to true clusters by label overlap; "
             "the orientation error is sign-insensitive (q ≡ −q).\n" % (N, ", ".join("%s %d" % kv for kv in SEEDS.items())))
    L.append("## Summary\n")
    L.append("| data set | mode | combine | K | ARI | position-mean error (cm) | orientation error, 4-vector (deg) | rotation angle (deg) | weight error | κ̂/κ | iterations/chain | time (s) |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (name, mode, comb), r in results.items():
        ev = r["ev"]
        L.append("| %s | %s | %s | %d | %.3f | %s | %s | %s | %s | %s | %s%s | %.1f |" % (
            name, mode, comb, len(r["comps"]), r["ari"], ms(ev["pos"], "%.3f"), ms(ev["ori"]), ms(ev["rot"]),
            ms(ev["w"], "%.3f"), ms(ev["kr"]), r["rec"]["iterations_per_chain"], "" if r["converged"] else " (not converged)", r["secs"]))
    L.append("\nThe thesis's own results for the same experiments (its text and Tables 2–7; 15,000 iterations, "
             "κ prior a = 5, b = 4.7, the mean orientations' prior vMF(m₀, t) at the data's own mean and concentration "
             "(`--mean-prior data`), plain vMF, its 0.5/0.5 combination rule):\n")
    L.append("| data set | mode | K | position-mean error (cm) | orientation error (deg) | weights | fitted κ (truth: 200, 200, 50, 50) |")
    L.append("|---|---|---|---|---|---|---|")
    for (name, mode), t in THESIS.items():
        L.append("| %s | %s | %s | %s | %s | %s | %s |" % (name, mode, t["k"], t["pos"], t["ori"], t["w"], t["kappa"]))
    L.append("\nWhat a user would pick instead, on the same data in the same run: scikit-learn's "
             "`BayesianGaussianMixture(weight_concentration_prior_type='dirichlet_process', n_components=10)` "
             "(K counts components of weight ≥ 0.05):\n")
    L.append("| data set | garrt-fit K | garrt-fit ARI | garrt-fit time (s) | sklearn input | sklearn K | sklearn ARI | sklearn time (s) |")
    L.append("|---|---|---|---|---|---|---|---|")
    for name in SEEDS:
        g = results[(name, "joint", "product")]
        for kind in ("positions (3-D)", "positions + quaternion (7-D)"):
            s = sk[(name, kind)]
            L.append("| %s | %d | %.3f | %.1f | %s | %d | %.3f | %.2f |" % (name, len(g["comps"]), g["ari"], g["secs"], kind, s["k"], s["ari"], s["secs"]))
    L.append("\n## Choice of m, the number of auxiliary components\n")
    L.append("Fit of each data set by the single-site sampler (`--moves gibbs`, where m matters) with m auxiliary "
             "components; iterations per chain until split-R̂ < 1.01 and ESS ≥ 100, "
             "wall time, and bulk ESS of the log-posterior per second (higher is better); one run each, so "
             "differences of a factor 2 are within run-to-run noise. m = 1 mixes clearly worst; m = 2–10 are "
             "alike within that noise, and m = 3 is kept as the default because each iteration's cost grows with m.\n")
    L.append("| m | " + " | ".join("%s: K, iterations, s, ESS/s" % n for n in SEEDS) + " |")
    L.append("|---|" + "---|" * len(SEEDS))
    for m in (1, 2, 3, 5, 10):
        cells = []
        for n in SEEDS:
            r = mstudy[(m, n)]
            cells.append("%d, %d%s, %.1f, %.0f" % (r["k"], r["it"], "" if r["conv"] else " (not converged)", r["secs"], r["ess"] / r["secs"]))
        L.append("| %d | %s |" % (m, " | ".join(cells)))
    for name in SEEDS:
        L.append("\n## %s\n" % TITLES[name])
        L.append("![%s](img/validation/%s.png)\n" % (name, name))
        tc = truth(name)
        for (n2, mode, comb), r in results.items():
            if n2 != name:
                continue
            L.append("**mode %s, combine %s** — K = %d, ARI = %.3f, R̂ (K, log-posterior, α) = %s\n" % (
                mode, comb, len(r["comps"]), r["ari"],
                ", ".join("%.3f" % r["rec"]["diagnostics"]["rhat"][q] for q in ("k", "log_posterior", "alpha"))))
            L.append("| cluster | weight (truth) | μ (truth) | covariance | κ (truth) | μ_cyc [w,x,y,z] (truth) |")
            L.append("|---|---|---|---|---|---|")
            for i, j in r["ev"]["pairs"]:
                if j >= len(r["comps"]):
                    continue
                c, t = r["comps"][j], tc[i]
                qf = c["q"] * (1 if np.dot(c["q"], t["q"]) >= 0 else -1)
                L.append("| %d | %.3f (%.3f) | [%s] ([%s]) | %s | %.1f (%g) | [%s] ([%s]) |" % (
                    i + 1, c["weight"], t["weight"], ", ".join("%.2f" % v for v in c["mean"]),
                    ", ".join("%g" % v for v in t["mean"]),
                    "; ".join(", ".join("%.2f" % v for v in row) for row in c["cov"]), c["kappa"], t["kappa"],
                    ", ".join("%.3f" % v for v in qf), ", ".join("%.3f" % v for v in t["q"])))
            L.append("")
    with open(os.path.join(ROOT, "docs", "validation.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    print("wrote docs/validation.md")


if __name__ == "__main__":
    main()
