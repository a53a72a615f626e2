#!/usr/bin/env bash
# Regenerates the box's mesh, graspability map and density, from the repository root:
#   data/objects/box/make_box.sh [BUILD_DIR]   (default: build)
# box.stl: a 50 x 70 x 150 mm box as binary STL in millimetres (garrt-mesh). graspmap.csv: antipodal
# sampling on the mesh (100 surface samples, the other garrt-graspmap defaults, seed 1; docs/graspmap.md, "Any mesh"). density.json:
# garrt-fit on the grasps of quality >= 0.7, seed 1 (the mug's settings, make_density.sh).
set -euo pipefail
cd "$(dirname "$0")/../../.."
b="${1:-build}/tools"
"$b/garrt-mesh" --box 0.05,0.07,0.15 --units mm --binary -o data/objects/box/box.stl
"$b/garrt-graspmap" --object data/objects/box/box.yaml --gripper data/robots/up6/gripper.yaml --samples 100 --seed 1 \
  -o data/objects/box/graspmap.csv
# The default stopping rule (--iterations auto) does not converge on this map (it stops at the cap of
# 20000 iterations per chain, split-R-hat of K 1.81, exit 1, minutes; the fixed fit below takes
# about 7 s): its grasp families are continuous (anywhere along a face, every roll), so the fit runs a fixed 600
# iterations per chain and does not converge (split-R-hat of K 2.96, K = 32): docs/graspmap.md, "Any mesh".
"$b/garrt-fit" data/objects/box/graspmap.csv --min-quality 0.7 --seed 1 --min-weight 0.01 --iterations 600 --object box \
  -o data/objects/box/density.json
