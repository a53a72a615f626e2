#!/usr/bin/python3
"""Compares two output trees of scripts/check-identical file by file.

JSON files are compared after removing wall-clock fields (their names are in TIMING_KEYS: the only
fields allowed to differ between two runs with the same seed); the trace CSV without its seconds
column; the OMPL benchmark logs without their time, host and date lines; every other file byte for
byte. Paths inside the output trees are compared relative to them. Prints one line per file and exits 1 when any differs or is missing on one side.
"""
import json
import sys
from pathlib import Path

TIMING_KEYS = {"wall_time_s", "chain_seconds", "time_s", "smoothing_time_s", "total_seconds", "seconds"}


def strip_timing(x):
    if isinstance(x, dict):
        return {k: strip_timing(v) for k, v in x.items() if k not in TIMING_KEYS}
    if isinstance(x, list):
        return [strip_timing(v) for v in x]
    return x


def normalised(path: Path, root: Path) -> bytes:
    data = path.read_bytes()
    if path.suffix == ".json":
        # Inputs given as paths inside the output tree (garrt-fit's data.file) name the tree, which
        # differs between the two runs by construction.
        text = data.decode().replace(str(root), "<out>")
        return json.dumps(strip_timing(json.loads(text)), sort_keys=True).encode()
    if path.name.endswith("trace.csv"):
        rows = data.decode().splitlines()
        col = rows[0].split(",").index("seconds")
        return "\n".join(",".join(c for i, c in enumerate(r.split(",")) if i != col) for r in rows).encode()
    if path.suffix == ".log":  # OMPL benchmark log: drop the clock, host and per-run time cells
        out = []
        for line in data.decode().splitlines():
            if line.startswith(("Running on", "Starting at")) or "seconds spent" in line:
                continue
            if line.endswith("; "):
                cells = line.split("; ")
                line = "; ".join(cells[:13] + cells[14:-2])  # simplification time and time
            out.append(line)
        return "\n".join(out).encode()
    return data


def main(old: Path, new: Path) -> int:
    files = sorted({p.relative_to(old) for p in old.rglob("*") if p.is_file()} |
                   {p.relative_to(new) for p in new.rglob("*") if p.is_file()})
    bad = 0
    for rel in files:
        a, b = old / rel, new / rel
        if not a.exists() or not b.exists():
            print(f"MISSING  {rel} ({'old' if not a.exists() else 'new'} side)")
            bad += 1
            continue
        same = normalised(a, old) == normalised(b, new)
        print(f"{'same    ' if same else 'DIFFERS '} {rel}")
        bad += 0 if same else 1
    print(f"check-identical: {len(files) - bad} passed, {bad} failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]), Path(sys.argv[2])))
