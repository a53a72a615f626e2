#!/usr/bin/python3
"""Figures of a garrt-stroke report directory (Debian python3-matplotlib, no other dependency).

    scripts/docs/stroke_report.py REPORT_DIR [-o FIGURE_DIR]

Writes into FIGURE_DIR (default REPORT_DIR):
  composition_<group>.png  trials per cluster and target, one bar chart per group (thesis Figs. 5.7, 5.10);
  profiles.png             wrist speed and hand angular speed of one trial per group and target with
                           the detected onset, peak, offset and closure (needs profiles.csv).
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def composition_figures(report, out):
    rows = read_csv(os.path.join(report, "composition.csv"))
    groups = list(dict.fromkeys(r["group"] for r in rows))
    written = []
    for g in groups:
        rs = [r for r in rows if r["group"] == g]
        targets = list(dict.fromkeys(r["target"] for r in rs))
        clusters = sorted({int(r["cluster"]) for r in rs})
        count = {(int(r["cluster"]), r["target"]): int(r["count"]) for r in rs}
        fig, ax = plt.subplots(figsize=(5.0, 3.2))
        width = 0.8 / max(len(clusters), 1)
        for k, c in enumerate(clusters):
            xs = [i + (k - (len(clusters) - 1) / 2.0) * width for i in range(len(targets))]
            ax.bar(xs, [count.get((c, t), 0) for t in targets], width,
                   label="unassigned" if c == 0 else "cluster %d" % c)
        ax.set_xticks(range(len(targets)))
        ax.set_xticklabels(targets)
        ax.set_ylabel("trials")
        ax.set_title("%s: cluster composition by target" % g)
        ax.legend(frameon=False, fontsize=8)
        fig.tight_layout()
        path = os.path.join(out, "composition_%s.png" % g)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def profile_figure(report, out):
    path = os.path.join(report, "profiles.csv")
    if not os.path.exists(path):
        return []
    rows = read_csv(path)
    events = {(t["subject"], t["target"], t["trial"]): t for t in read_csv(os.path.join(report, "trials.csv"))}
    keys = list(dict.fromkeys((r["group"], r["subject"], r["target"], r["trial"]) for r in rows))
    groups = list(dict.fromkeys(k[0] for k in keys))
    targets = list(dict.fromkeys(k[2] for k in keys))
    fig, axes = plt.subplots(len(groups), len(targets), figsize=(3.0 * len(targets), 2.4 * len(groups)),
                             squeeze=False, sharey="row")
    for (g, s, t, tr) in keys:
        ax = axes[groups.index(g)][targets.index(t)]
        rs = [r for r in rows if (r["group"], r["subject"], r["target"], r["trial"]) == (g, s, t, tr)]
        time = [float(r["time_s"]) for r in rs]
        ax.plot(time, [float(r["wrist_speed"]) for r in rs], color="C0", lw=1.2, label="wrist speed")
        ax2 = ax.twinx()
        ax2.plot(time, [float(r["hand_angular_speed_deg_s"]) for r in rs], color="C1", lw=0.9,
                 label="hand angular speed")
        ax2.tick_params(labelsize=7, colors="C1")
        e = events.get((s, t, tr), {})
        for name, colour in (("onset_s", "k"), ("peak_speed_s", "C2"), ("offset_s", "k"), ("closure_s", "C3")):
            if e.get(name):
                ax.axvline(float(e[name]), color=colour, ls="--", lw=0.8)
        ax.set_title("%s %s trial %s (%s)" % (g, t, tr, s), fontsize=8)
        ax.tick_params(labelsize=7)
        ax.set_xlabel("t (s)", fontsize=7)
    axes[0][0].set_ylabel("wrist speed", fontsize=8)
    fig.suptitle("Speed profiles; dashed: onset, peak (green), offset, closure (red); orange: hand deg/s",
                 fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "profiles.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return [path]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("report")
    p.add_argument("-o", "--output", help="figure directory (default: the report directory)")
    a = p.parse_args()
    out = a.output or a.report
    os.makedirs(out, exist_ok=True)
    for f in composition_figures(a.report, out) + profile_figure(a.report, out):
        print(f, file=sys.stderr)


if __name__ == "__main__":
    main()
