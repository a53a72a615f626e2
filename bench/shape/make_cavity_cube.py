#!/usr/bin/env python3
"""A cube of many small cavities, to time the mesh reader's shell nesting (garrt-mesh --object).

Writes OUT_DIR/cavity_cube.stl (binary, millimetres) and OUT_DIR/cavity_cube.yaml: a 100 mm cube,
each face split into N x N squares of two triangles (N = 180 gives 388,800 triangles), holding
CAVITIES cubes of 1 mm on a regular lattice, their normals pointing into the cavity (correctly
oriented, so nothing needs repairing; --flip K inverts every K-th one). --cavities 0 writes the
cube alone, the baseline.

  bench/shape/make_cavity_cube.py /tmp/cc --cavities 2000
  time build/tools/garrt-mesh --object /tmp/cc/cavity_cube.yaml -o /tmp/cc/out.stl
"""
import argparse
import math
import pathlib
import struct


def cube_faces(h, n):
    """The outer cube's triangles, outward normals, each face an n x n grid."""
    step = 2 * h / n
    for a in range(3):
        u, v = (a + 1) % 3, (a + 2) % 3
        for s in (1, -1):
            for i in range(n):
                for j in range(n):
                    def p(di, dj):
                        q = [0.0, 0.0, 0.0]
                        q[a] = s * h
                        q[u] = -h + (i + di) * step
                        q[v] = -h + (j + dj) * step
                        return q
                    for t in ((p(0, 0), p(1, 0), p(1, 1)), (p(0, 0), p(1, 1), p(0, 1))):
                        yield t if s > 0 else (t[0], t[2], t[1])


def small_cube(c, h, inward):
    """A cube of half-size h about c: 12 triangles, outward normals unless inward."""
    corners = [[c[k] + h * (1 if (i >> k) & 1 else -1) for k in range(3)] for i in range(8)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    for q in quads:
        for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3])):
            tri = tuple(corners[i] for i in t)
            yield (tri[0], tri[2], tri[1]) if inward else tri


def lattice(count, h):
    """count centres spread on a lattice inside the cube of half-size h, 5 mm from its faces."""
    side = math.ceil(count ** (1 / 3))
    span = 2 * (h - 5)
    for i in range(count):
        x, y, z = i % side, (i // side) % side, i // (side * side)
        yield [-(h - 5) + span * (k + 0.5) / side for k in (x, y, z)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--cavities", type=int, default=2000)
    ap.add_argument("--n", type=int, default=180)
    ap.add_argument("--flip", type=int, default=0, help="invert every K-th cavity (0: none)")
    args = ap.parse_args()
    out = pathlib.Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tris = list(cube_faces(50.0, args.n))
    for k, c in enumerate(lattice(args.cavities, 50.0)):
        flipped = args.flip > 0 and k % args.flip == 0
        tris.extend(small_cube(c, 0.5, inward=not flipped))
    with open(out / "cavity_cube.stl", "wb") as f:
        f.write(b"cavity cube".ljust(80, b"\0"))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<12fH", 0, 0, 0, *t[0], *t[1], *t[2], 0))
    (out / "cavity_cube.yaml").write_text(
        "format: garrt-object\nversion: 1\ntype: mesh\nname: cavity cube\nmesh: cavity_cube.stl\nunits: mm\n")
    print(f"{len(tris)} triangles, {args.cavities} cavities")


if __name__ == "__main__":
    main()
