#!/usr/bin/python3
"""Figures and the component table of a density fitted to a graspability map (docs/graspmap.md).

    scripts/docs/graspmap_figures.py MAP.csv DENSITY.json ASSIGNMENTS.csv -o FIGURE_PREFIX [--min-quality 0.7]

MAP.csv is a garrt-graspmap output (x, y, z in cm, quaternion [w, x, y, z], quality, type);
DENSITY.json and ASSIGNMENTS.csv come from `garrt-fit MAP.csv --min-quality Q --assignments ...`.
Writes FIGURE_PREFIX-types.png (the grasps of quality >= Q coloured by type) and
FIGURE_PREFIX-components.png (the same grasps coloured by the fitted component), each with TCP
positions around the mug (side and top views) and approach directions on the sphere; prints a
Markdown table of the components: weight, kappa, mean position, mean approach, and the grasp types
each holds. Debian python3-matplotlib and numpy only.
"""
import argparse
import csv
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TYPE_COLOURS = {"handle": "#d95f02", "body": "#1b9e77", "rim": "#7570b3", "none": "#999999"}
CYCLE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
         "#17becf", "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173", "#3182bd", "#e6550d", "#31a354"]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def quat_to_matrix(w, x, y, z):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def approach(row):
    r = quat_to_matrix(*(float(row[k]) for k in ("qw", "qx", "qy", "qz")))
    return r[:, 2]


def draw_mug(ax_side, ax_top):
    # Outline of the bundled mug (data/objects/mug/mug.yaml), cm: body radius 4.1, height 9.5,
    # handle arc of radius 3.0 about (3.9, 5.0) in the x-z plane, tube radius 0.5.
    kw = dict(color="#555555", lw=0.8)
    ax_side.plot([-4.1, -4.1, 4.1, 4.1], [9.5, 0, 0, 9.5], **kw)
    phi = np.linspace(-math.pi / 2 * 0.93, math.pi / 2 * 0.93, 50)
    ax_side.plot(3.9 + 3.0 * np.cos(phi), 5.0 + 3.0 * np.sin(phi), **kw)
    t = np.linspace(0, 2 * math.pi, 100)
    ax_top.plot(4.1 * np.cos(t), 4.1 * np.sin(t), **kw)
    ax_top.plot([4.1, 6.9], [0, 0], color="#555555", lw=3)


def figure(rows, colours, labels, title, out):
    fig = plt.figure(figsize=(11, 3.9))
    ax_side = fig.add_subplot(1, 3, 1)
    ax_top = fig.add_subplot(1, 3, 2)
    ax_sph = fig.add_subplot(1, 3, 3, projection="3d")
    draw_mug(ax_side, ax_top)
    for label in dict.fromkeys(labels):
        idx = [i for i, l in enumerate(labels) if l == label]
        p = np.array([[float(rows[i][k]) for k in ("x", "y", "z")] for i in idx])
        a = np.array([approach(rows[i]) for i in idx])
        c = colours[label]
        ax_side.scatter(p[:, 0], p[:, 2], s=3, color=c, label=str(label))
        ax_top.scatter(p[:, 0], p[:, 1], s=3, color=c)
        ax_sph.scatter(a[:, 0], a[:, 1], a[:, 2], s=3, color=c)
    ax_side.set_xlabel("x (cm)")
    ax_side.set_ylabel("z (cm)")
    ax_side.set_title("TCP positions, side (x-z)")
    ax_top.set_xlabel("x (cm)")
    ax_top.set_ylabel("y (cm)")
    ax_top.set_title("TCP positions, top (x-y)")
    for ax in (ax_side, ax_top):
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, lw=0.3)
    ax_sph.set_title("approach directions (TCP z)")
    ax_sph.set_xlim(-1, 1)
    ax_sph.set_ylim(-1, 1)
    ax_sph.set_zlim(-1, 1)
    ax_sph.set_xlabel("x")
    ax_sph.set_ylabel("y")
    ax_sph.set_zlabel("z")
    ax_side.legend(fontsize=7, markerscale=3, loc="lower left", ncol=2, framealpha=0.8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("map")
    ap.add_argument("density")
    ap.add_argument("assignments")
    ap.add_argument("-o", "--output", required=True, help="figure file prefix")
    ap.add_argument("--min-quality", type=float, default=0.7)
    args = ap.parse_args(argv)

    total = read_rows(args.map)
    rows = read_rows(args.assignments)  # the rows garrt-fit used, with their columns carried through
    kept = sum(1 for r in total if float(r["quality"]) >= args.min_quality)
    if len(rows) != kept or "type" not in rows[0]:
        print(f"graspmap_figures: {args.assignments} has {len(rows)} rows, {args.map} has {kept} with quality "
              f">= {args.min_quality} (or no type column)", file=sys.stderr)
        return 2
    with open(args.density) as f:
        density = json.load(f)
    comps = density["components"]

    types = [r["type"] for r in rows]
    figure(rows, TYPE_COLOURS, types, f"{args.map}: {len(rows)} grasps of quality >= {args.min_quality}, by type",
           args.output + "-types.png")
    clusters = [int(r["cluster"]) for r in rows]
    names = [f"component {c}" for c in clusters]
    ccol = {f"component {c}": CYCLE[c % len(CYCLE)] for c in set(clusters)}
    order = sorted(range(len(rows)), key=lambda i: clusters[i])
    figure([rows[i] for i in order], ccol, [names[i] for i in order],
           f"the same grasps by fitted component (K = {len(comps)})", args.output + "-components.png")

    all_types = [t for t in TYPE_COLOURS if t in set(types)]
    print("| component | weight | κ | mean position (cm) | mean approach | " + " | ".join(all_types) + " |")
    print("|---|---|---|---|---|" + "---|" * len(all_types))
    for j, c in enumerate(comps):
        members = [types[i] for i, k in enumerate(clusters) if k == j]
        q = c["orientation"]["mean"]
        a = quat_to_matrix(*q)[:, 2]
        m = c["position"]["mean"]
        counts = [str(members.count(t)) for t in all_types]
        print(f"| {j} | {c['weight']:.3f} | {c['orientation']['kappa']:.0f} | "
              f"({m[0]:.2f}, {m[1]:.2f}, {m[2]:.2f}) | ({a[0]:.2f}, {a[1]:.2f}, {a[2]:.2f}) | " + " | ".join(counts) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
