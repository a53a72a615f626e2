#!/usr/bin/env python3
"""Writes up6.urdf and gripper.yaml (beside this script): the Motoman UP6 with the FESTO
HGPL-25-60-A two-jaw gripper of the thesis's lab cell (thesis §4.3.1).

Every number is here, once; docs/robot.md says where each comes from and which are estimates.
Run with Debian's python3 (no third-party modules):  python3 data/robots/up6/make_up6_urdf.py
The output is deterministic; tests/robot checks the URDF against these kinematics.
"""

import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))

# --- Kinematics (published UP6 geometry, modified DH; metres) -------------------------------------
L_AXIS_HEIGHT = 0.450  # floor (base flange) to the L axis
A1 = 0.150             # S axis to L axis, horizontal
A2 = 0.570             # L axis to U axis (upper arm)
A3 = 0.130             # U axis to the R axis (forearm offset, upwards at zero)
D4 = 0.640             # U axis to the wrist centre along the forearm
D6 = 0.095             # wrist centre (B axis) to the tool flange face

# Joint limits in degrees (UP6 data sheet) and maximum speeds in deg/s (data sheet, unverified).
# Axis directions (our convention, right-hand rule): S +z; L +y (positive tilts the upper arm
# forwards); U -y (positive raises the forearm); R +x; B -y (B = -90 points the tool down at zero);
# T +x (along the tool axis at zero).
JOINTS = [
    # name,     axis,        lower, upper, speed
    ("joint_s", (0, 0, 1), -170.0, 170.0, 140.0),
    ("joint_l", (0, 1, 0), -90.0, 155.0, 160.0),
    ("joint_u", (0, -1, 0), -170.0, 190.0, 170.0),
    ("joint_r", (1, 0, 0), -180.0, 180.0, 335.0),
    ("joint_b", (0, -1, 0), -135.0, 135.0, 335.0),
    ("joint_t", (1, 0, 0), -350.0, 350.0, 500.0),
]

# --- Gripper: FESTO HGPL-25-60-A (60 mm total stroke) with the lab's fingers (estimates) ----------
# Gripper frame = flange frame: z out of the flange, jaws travel along y.
PALM = (0.046, 0.150, 0.070)    # body 46 x 150 x 60 mm plus a 10 mm adapter plate (estimate)
FINGER = (0.020, 0.012, 0.090)  # each finger: 20 mm wide (x), 12 mm thick (y), 90 mm long (z) (estimate)
# Largest opening between the finger faces. The HGPL-25-60-A's jaws travel 60 mm; the thesis's grasp
# map also holds the 82 mm mug body (its Table 9 clusters 1 and 3), which needs the fingers to open
# wider than that, so the model opens 0..100 mm (our choice, as if the fingers were mounted on the
# 100 mm stroke variant of the same gripper family; docs/robot.md).
STROKE = 0.100
TCP = 0.140                     # TCP on the gripper axis, 20 mm short of the fingertips (our choice)

# --- Collision primitives per link, in the link frame (estimates from photographs and drawings) -----
# ("box", (sx, sy, sz), (x, y, z), (r, p, y)) · ("cylinder", (radius, length), xyz, rpy) · ("sphere", (r,), xyz, rpy)
HALF_PI = math.pi / 2
COLLISION = {
    "base_link": [("box", (0.40, 0.40, 0.12), (0.0, 0.0, 0.06), (0, 0, 0))],
    "link_s": [("cylinder", (0.14, 0.24), (0.0, 0.0, 0.24), (0, 0, 0)),
               ("box", (0.30, 0.28, 0.18), (0.10, 0.0, 0.42), (0, 0, 0))],
    "link_l": [("box", (0.12, 0.14, 0.66), (0.0, 0.0, 0.27), (0, 0, 0))],
    "link_u": [("box", (0.22, 0.16, 0.24), (0.0, 0.0, 0.07), (0, 0, 0))],
    # Forearm tube, then the fork that carries the wrist (its arms beside the B axis).
    "link_r": [("cylinder", (0.055, 0.41), (0.315, 0.0, 0.0), (0, HALF_PI, 0)),
               ("box", (0.12, 0.02, 0.09), (0.58, 0.065, 0.0), (0, 0, 0)),
               ("box", (0.12, 0.02, 0.09), (0.58, -0.065, 0.0), (0, 0, 0))],
    "link_b": [("cylinder", (0.05, 0.11), (0.0, 0.0, 0.0), (HALF_PI, 0, 0))],
    "link_t": [("cylinder", (0.035, 0.025), (D6 - 0.0125, 0.0, 0.0), (0, HALF_PI, 0))],
    "gripper_palm": [("box", PALM, (0.0, 0.0, PALM[2] / 2), (0, 0, 0))],
    "finger_left": [("box", FINGER, (0.0, FINGER[1] / 2, FINGER[2] / 2), (0, 0, 0))],
    "finger_right": [("box", FINGER, (0.0, -FINGER[1] / 2, FINGER[2] / 2), (0, 0, 0))],
}
COLOURS = {"base_link": "grey", "link_s": "orange", "link_l": "orange", "link_u": "orange", "link_r": "orange",
           "link_b": "orange", "link_t": "grey", "gripper_palm": "dark", "finger_left": "dark", "finger_right": "dark"}


def f(x):
    """Shortest decimal that round-trips, without exponent noise for round numbers."""
    s = repr(float(x))
    return s[:-2] if s.endswith(".0") else s


def vec(v):
    return " ".join(f(x) for x in v)


def yvec(v):
    return "[" + ", ".join(f(x) for x in v) + "]"


def geometry(kind, dims):
    if kind == "box":
        return f'<box size="{vec(dims)}"/>'
    if kind == "cylinder":
        return f'<cylinder radius="{f(dims[0])}" length="{f(dims[1])}"/>'
    return f'<sphere radius="{f(dims[0])}"/>'


def link(name):
    if not COLLISION.get(name):
        return [f'  <link name="{name}"/>']
    out = [f'  <link name="{name}">']
    for kind, dims, xyz, rpy in COLLISION.get(name, []):
        origin = f'<origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>'
        out.append(f'    <visual>{origin}<geometry>{geometry(kind, dims)}</geometry>'
                   f'<material name="{COLOURS[name]}"/></visual>')
        out.append(f'    <collision>{origin}<geometry>{geometry(kind, dims)}</geometry></collision>')
    out.append("  </link>")
    return out


def joint(name, kind, parent, child, xyz, rpy=(0, 0, 0), axis=None, limit=None, mimic=None):
    out = [f'  <joint name="{name}" type="{kind}">',
           f'    <parent link="{parent}"/>', f'    <child link="{child}"/>',
           f'    <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>']
    if axis is not None:
        out.append(f'    <axis xyz="{vec(axis)}"/>')
    if limit is not None:
        lo, hi, vel, effort = limit
        out.append(f'    <limit lower="{f(lo)}" upper="{f(hi)}" velocity="{f(vel)}" effort="{f(effort)}"/>')
    if mimic is not None:
        out.append(f'    <mimic joint="{mimic}" multiplier="1" offset="0"/>')
    out.append("  </joint>")
    return out


def urdf():
    rad = math.radians
    lines = ['<?xml version="1.0"?>',
             "<!-- Motoman UP6 with a FESTO HGPL-25-60-A gripper. Generated by make_up6_urdf.py: edit that,",
             "     not this file. Zero configuration: upper arm vertical, forearm horizontal along +x,",
             "     tool axis along +x. Lengths in metres, angles in radians. See docs/robot.md. -->",
             '<robot name="motoman_up6">',
             '  <material name="orange"><color rgba="0.93 0.55 0.13 1"/></material>',
             '  <material name="grey"><color rgba="0.55 0.55 0.55 1"/></material>',
             '  <material name="dark"><color rgba="0.2 0.2 0.22 1"/></material>']
    for name in ["base_link", "link_s", "link_l", "link_u", "link_r", "link_b", "link_t", "flange",
                 "gripper_palm", "finger_left", "finger_right", "tcp"]:
        lines += link(name)
    origins = {"joint_s": (0, 0, 0), "joint_l": (A1, 0, L_AXIS_HEIGHT), "joint_u": (0, 0, A2),
               "joint_r": (0, 0, A3), "joint_b": (D4, 0, 0), "joint_t": (0, 0, 0)}
    chain = ["base_link", "link_s", "link_l", "link_u", "link_r", "link_b", "link_t"]
    for i, (name, axis, lo, hi, speed) in enumerate(JOINTS):
        lines += joint(name, "revolute", chain[i], chain[i + 1], origins[name], axis=axis,
                       limit=(rad(lo), rad(hi), rad(speed), 100))
    # Flange frame: z out of the flange face (ISO 9409 style), x pointing down at zero.
    lines += joint("joint_flange", "fixed", "link_t", "flange", (D6, 0, 0), rpy=(0, HALF_PI, 0))
    lines += joint("joint_gripper", "fixed", "flange", "gripper_palm", (0, 0, 0))
    lines += joint("finger_left_joint", "prismatic", "gripper_palm", "finger_left", (0, 0, PALM[2]),
                   axis=(0, 1, 0), limit=(0.0, STROKE / 2, 0.1, 100))
    lines += joint("finger_right_joint", "prismatic", "gripper_palm", "finger_right", (0, 0, PALM[2]),
                   axis=(0, -1, 0), limit=(0.0, STROKE / 2, 0.1, 100), mimic="finger_left_joint")
    lines += joint("joint_tcp", "fixed", "gripper_palm", "tcp", (0, 0, TCP))
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def gripper_yaml():
    return f"""# FESTO HGPL-25-60-A two-jaw gripper with the lab's fingers (thesis §4.3.1, Figure 4.3).
# Generated by make_up6_urdf.py together with up6.urdf: edit that script, not this file.
# Frame: the mount (flange) frame, z out of the flange, jaws closing along y. Metres.
format: garrt-gripper
version: 1
name: FESTO HGPL-25-60-A
palm: {yvec(PALM)}     # box from the mount face (z = 0) to z = palm[2]
finger: {yvec(FINGER)}  # each finger box from the palm's far face; inner faces at y = ±opening/2
stroke: {f(STROKE)}                # largest opening between the finger faces
tcp: {f(TCP)}                   # TCP distance from the mount face along z
urdf:                       # how the gripper appears in up6.urdf
  mount_link: flange
  palm_link: gripper_palm
  tcp_link: tcp
  finger_joints: [finger_left_joint, finger_right_joint]   # each slides opening/2
"""


def main():
    with open(os.path.join(HERE, "up6.urdf"), "w", encoding="utf-8") as fh:
        fh.write(urdf())
    with open(os.path.join(HERE, "gripper.yaml"), "w", encoding="utf-8") as fh:
        fh.write(gripper_yaml())


if __name__ == "__main__":
    main()
