#!/usr/bin/python3
"""Checks the module graph of docs/design.md against the code.

Every `#include "garrt/..."` in a module's headers (include/garrt/<m>/, include/garrt/<m>.hpp) and
sources (src/<m>/) must name the module itself or one it may use (MAY_USE below, the table of
docs/design.md), and MAY_USE must be acyclic. Prints each violation as file:line and exits 1.
"""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

MAY_USE = {
    "base": set(),
    "stats": {"base"},
    "geometry": {"base"},
    "io": {"base", "geometry"},
    "density": {"base", "stats", "geometry", "io"},
    "dpmm": {"base", "stats", "geometry", "io", "density"},
    "motion": {"base", "stats", "geometry", "io", "density", "dpmm"},
    "shape": {"base"},
    "robot": {"base", "geometry", "io", "shape"},
    "grasp": {"base", "stats", "geometry", "io", "density", "shape", "robot"},
    "scene": {"base", "stats", "geometry", "io", "density", "shape", "robot", "grasp"},
    "planning": {"base", "stats", "geometry", "io", "density", "shape", "robot", "grasp", "scene"},
    "view": {"base", "stats", "geometry", "io", "density", "shape", "robot", "grasp", "scene"},
}
BASE_HEADERS = {"error.hpp", "constants.hpp"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"garrt/([^"]+)"')


def module_of_include(path: str) -> str:
    head = path.split("/", 1)
    if len(head) == 1:
        return "base" if path in BASE_HEADERS else path.removesuffix(".hpp")
    return head[0]


def files_of(module: str):
    if module == "base":
        yield from (ROOT / "include/garrt" / h for h in sorted(BASE_HEADERS) if (ROOT / "include/garrt" / h).exists())
        return
    umbrella = ROOT / "include/garrt" / f"{module}.hpp"
    if umbrella.exists():
        yield umbrella
    for folder in (ROOT / "include/garrt" / module, ROOT / "src" / module):
        if folder.is_dir():
            yield from sorted(p for p in folder.rglob("*") if p.suffix in {".hpp", ".cpp", ".h"})


def acyclic(graph) -> bool:
    state = {}

    def visit(n):
        if state.get(n) == 1:
            return False
        if state.get(n) == 2:
            return True
        state[n] = 1
        ok = all(visit(m) for m in graph[n])
        state[n] = 2
        return ok

    return all(visit(n) for n in graph)


def main() -> int:
    bad = []
    if not acyclic(MAY_USE):
        bad.append("MAY_USE has a cycle")
    checked = 0
    for module, allowed in MAY_USE.items():
        for f in files_of(module):
            checked += 1
            for no, line in enumerate(f.read_text().splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                used = module_of_include(m.group(1))
                if used != module and used not in allowed:
                    bad.append(f"{f.relative_to(ROOT)}:{no}: module {module} includes garrt/{m.group(1)} "
                               f"(module {used}, not in docs/design.md's graph)")
    for b in bad:
        print(b)
    print(f"module graph: {checked} files checked")
    print(f"{0 if bad else 1} passed, {1 if bad else 0} failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
