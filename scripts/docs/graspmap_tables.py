#!/usr/bin/python3
"""Markdown tables of a graspability map (docs/graspmap.md): rows per type with a histogram of the
grades, and rows per canonical grasp (the `name` column of maps made with --around).

    scripts/docs/graspmap_tables.py MAP.csv

Standard library only.
"""
import collections
import csv
import sys


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[0], newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    q = [float(r["quality"]) for r in rows]
    print(f"{len(rows)} rows, {sum(1 for v in q if v > 0)} with quality > 0, {sum(1 for v in q if v >= 0.7)} with "
          f"quality >= 0.7.\n")
    bins = ["(0, 0.1)"] + [f"[{k / 10:.1f}, {(k + 1) / 10:.1f})" for k in range(1, 9)] + ["[0.9, 1]"]
    print("| type | rows | quality ≥ 0.7 | mean quality | " + " | ".join(bins) + " |")
    print("|---|---|---|---|" + "---|" * len(bins))
    for t in ("handle", "body", "rim", "none"):
        g = [float(r["quality"]) for r in rows if r["type"] == t]
        if not g:
            continue
        hist = [0] * 10
        for v in g:
            if v > 0:
                hist[min(9, int(v * 10))] += 1
        cells = [str(h) for h in hist] if t != "none" else [""] * 10
        print(f"| {t} | {len(g)} | {sum(1 for v in g if v >= 0.7)} | {sum(g) / len(g):.3f} | " + " | ".join(cells) + " |")
    if "name" in rows[0]:
        print("\n| canonical grasp | type | rows | quality ≥ 0.7 | mean quality |")
        print("|---|---|---|---|---|")
        by = collections.OrderedDict()
        for r in rows:
            by.setdefault(r["name"], []).append(r)
        for name, rs in by.items():
            types = collections.Counter(r["type"] for r in rs if r["type"] != "none")
            g = [float(r["quality"]) for r in rs]
            print(f"| {name} | {types.most_common(1)[0][0] if types else 'none'} | {len(rs)} | "
                  f"{sum(1 for v in g if v >= 0.7)} | {sum(g) / len(g):.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
