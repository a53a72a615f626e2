#!/usr/bin/python3
"""Writes the canonical grasps of the bundled mug: the grasps an expert would demonstrate, around
which garrt-graspmap --around draws the jittered demonstrations of the graspability maps
(docs/graspmap.md, "Demonstrations"). Standard library only; run from anywhere:

    data/objects/mug/make_canonical_grasps.py

Writes canonical_grasps.csv (the standard map: 8 grasps) and canonical_grasps_rich.csv (the rich
map: 27 grasps, approaches from above and tilted ones among them) beside this script.

Frames and units: TCP pose in the mug's object frame (data/objects/mug/mug.yaml: origin at the
centre of the bottom face, z up the axis, handle on +x), centimetres, quaternion [w, x, y, z].
The TCP frame of data/robots/up6/gripper.yaml: +z is the approach (from the gripper towards the
object), the jaws close along ±y. psi is the azimuth the gripper comes from (0 = the handle side).

The mug's numbers below are those of mug.yaml (outer radius 4.1, height 9.5, wall 0.4; handle arc
of radius 3.0 about x = 3.9, z = 5.0 with a 0.5 tube: its outermost centre-line point is
(6.9, 0, 5.0)).
"""
import math
import os

R, H, WALL = 4.1, 9.5, 0.4
HANDLE_C = (3.9, 5.0)  # arc centre (x, z)
HANDLE_R = 3.0


def normalise(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def quaternion(cols):
    """[w, x, y, z] (w >= 0) of the rotation whose columns are x, y, z."""
    (m00, m10, m20), (m01, m11, m21), (m02, m12, m22) = cols
    t = m00 + m11 + m22
    if t > 0:
        s = 2.0 * math.sqrt(1.0 + t)
        q = [0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s]
    elif m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        q = [(m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s]
    elif m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        q = [(m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        q = [(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s]
    if q[0] < 0:
        q = [-c for c in q]
    return normalise(q)


def pose(name, position, approach, closing):
    """A TCP pose from its approach (+z) and closing (+y) directions; closing is made orthogonal."""
    z = normalise(approach)
    d = sum(a * b for a, b in zip(closing, z))
    y = normalise([c - d * a for c, a in zip(closing, z)])
    x = cross(y, z)
    return (name, position, quaternion((x, y, z)))


def rad(deg):
    return math.radians(deg)


def handle(name, phi_deg=0.0, tilt_deg=0.0):
    """The handle at arc angle phi (0 = its outermost point), gripper coming from outside the loop
    along the arc's outward normal tilted by tilt in the handle's plane (positive = from above);
    the jaws close across the tube (±y)."""
    phi = rad(phi_deg)
    p = [HANDLE_C[0] + HANDLE_R * math.cos(phi), 0.0, HANDLE_C[1] + HANDLE_R * math.sin(phi)]
    out = phi + rad(tilt_deg)  # direction the gripper comes from, in the x-z plane
    return pose(name, p, [-math.cos(out), 0.0, -math.sin(out)], [0.0, 1.0, 0.0])


def body_side(name, psi_deg, z=H / 2, elevation_deg=0.0):
    """The body from the side: TCP on the axis, gripper at azimuth psi and elevation (positive =
    from above), jaws closing horizontally across the body."""
    psi, el = rad(psi_deg), rad(elevation_deg)
    frm = [math.cos(el) * math.cos(psi), math.cos(el) * math.sin(psi), math.sin(el)]
    return pose(name, [0.0, 0.0, z], [-c for c in frm], [-math.sin(psi), math.cos(psi), 0.0])


def body_top(name, jaw_deg=90.0, z=6.0):
    """The body from straight above, fingers either side of it: TCP on the axis at height z (the
    palm 3.5 cm above the rim, the fingertips 4 cm above the table), jaws closing horizontally at
    azimuth jaw_deg (90 = along y)."""
    j = rad(jaw_deg)
    return pose(name, [0.0, 0.0, z], [0.0, 0.0, -1.0], [math.cos(j), math.sin(j), 0.0])


def rim(name, psi_deg, lean_deg=0.0):
    """The wall at the rim from above, one jaw inside the cup: TCP over the mid-wall circle at
    azimuth psi, approach down (leaning outwards by lean), jaws closing radially."""
    psi, lean = rad(psi_deg), rad(lean_deg)
    radial = [math.cos(psi), math.sin(psi), 0.0]
    r_mid = R - WALL / 2
    approach = [math.sin(lean) * radial[0], math.sin(lean) * radial[1], -math.cos(lean)]
    closing = [math.cos(lean) * radial[0], math.cos(lean) * radial[1], math.sin(lean)]
    # TCP 1.5 cm below the rim: the fingertips reach 3.5 cm into the cup, the pads' centre near the rim.
    return pose(name, [r_mid * radial[0], r_mid * radial[1], H - 1.5], approach, closing)


def standard():
    # An expert at a table: the handle from outside; the body from the side opposite the handle and
    # the two diagonals behind it (from the sides at +-90 deg the jaws, closing along x, would hit
    # the handle), and from straight above; the rim from above at the three sides away from the handle.
    return ([handle("handle")] +
            [body_side(f"body-side-{psi}", psi) for psi in (135, 180, 225)] +
            [body_top("body-top")] +
            [rim(f"rim-{psi}", psi) for psi in (90, 180, 270)])


def rich():
    # More of everything: the handle at three arc points and tilted from above and below; the body
    # from five azimuths at two heights, from 45 deg above, and from above with the jaws at three
    # angles; the rim at seven azimuths. (From psi = 112 or 248 deg, or on a rim grasp leaning out
    # by 30 deg, the measure finds the jaws on the handle or off the wall: left out.)
    out = [handle("handle"), handle("handle-up", 25.0), handle("handle-down", -25.0)]
    out += [handle(f"handle-tilt{t:+d}", 0.0, t) for t in (30, 60, -30)]
    out += [body_side(f"body-side-{psi}", psi) for psi in (135, 158, 180, 202, 225)]
    out += [body_side(f"body-above-{psi}", psi, elevation_deg=45.0) for psi in (135, 180, 225)]
    out += [body_top(f"body-top-{j}", j) for j in (60, 90, 120)]
    out += [rim(f"rim-{psi}", psi) for psi in (45, 90, 135, 180, 225, 270, 315)]
    out += [body_side(f"body-low-{psi}", psi, z=2.5) for psi in (135, 180, 225)]
    return out


def write(path, grasps, what):
    with open(path, "w") as f:
        f.write(f"# Canonical grasps of the bundled mug ({what}); made by make_canonical_grasps.py, do not edit.\n")
        f.write("# units: cm; frame: TCP pose in the mug's object frame; quaternion [w, x, y, z].\n")
        f.write("name,x,y,z,qw,qx,qy,qz\n")
        for name, p, q in grasps:
            f.write(name + "," + ",".join(repr(round(c, 12) + 0.0) for c in list(p) + q) + "\n")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    write(os.path.join(here, "canonical_grasps.csv"), standard(), "standard map")
    write(os.path.join(here, "canonical_grasps_rich.csv"), rich(), "rich map")


if __name__ == "__main__":
    main()
