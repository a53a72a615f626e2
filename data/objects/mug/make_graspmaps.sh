#!/usr/bin/env bash
# Regenerates the mug's graspability maps (docs/graspmap.md) with garrt-graspmap, from the
# repository root: data/objects/mug/make_graspmaps.sh [BUILD_DIR]   (default: build)
# The output does not depend on the thread count; the same seed gives the same files byte for byte.
#
# Both maps are demonstrations, the way an expert's map is made: canonical grasps
# (canonical_grasps*.csv, written by make_canonical_grasps.py), each placed 300 times with the
# scatter of a hand placing the gripper (0.3 cm per position axis, 3 degrees per rotation axis),
# every placement graded by the quality measure; failures stay in the map with quality 0.
set -euo pipefail
cd "$(dirname "$0")/../../.."
tool="${1:-build}/tools/garrt-graspmap"
inputs=(--object data/objects/mug/mug.yaml --gripper data/robots/up6/gripper.yaml)
/usr/bin/python3 data/objects/mug/make_canonical_grasps.py

# Standard map: 8 canonical grasps (handle; body from three sides and from above; rim at three sides).
"$tool" "${inputs[@]}" --seed 1 --around data/objects/mug/canonical_grasps.csv --per-pose 300 --jitter 0.3,3 \
  -o data/objects/mug/graspmap.csv

# Rich map for the cluttered scene: 27 canonical grasps, tilted handle approaches and more body
# and rim grasps from above among them.
"$tool" "${inputs[@]}" --seed 1 --around data/objects/mug/canonical_grasps_rich.csv --per-pose 300 --jitter 0.3,3 \
  -o data/objects/mug/graspmap_rich.csv
