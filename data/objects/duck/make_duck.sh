#!/usr/bin/env bash
# Regenerates the duck's graspability map and density, from the repository root:
#   data/objects/duck/make_duck.sh [BUILD_DIR]   (default: build)
# The mesh is not ours and not copied: duck.yaml names /usr/share/assimp/models/Collada/duck.dae of
# Debian's assimp-testmodels (scripts/install-deps installs it). graspmap.csv: antipodal sampling on
# the mesh with garrt-graspmap's defaults (300 surface samples), seed 1. density.json: garrt-fit's
# defaults on the grasps of quality >= 0.7, seed 1, --min-weight 0.01 as for the mug
# (make_density.sh), but at most 2000 iterations per chain: the default stopping rule does not
# stop on this map's continuous grasp families (R-hat of K still 1.93 at 2000 iterations, singleton
# moves from iteration 1000 on; the default cap of 20000 would take minutes and not converge
# either), so the density is NOT converged and garrt-fit exits 1.
# docs/graspmap.md, "Any mesh", reports both.
set -euo pipefail
cd "$(dirname "$0")/../../.."
b="${1:-build}/tools"
"$b/garrt-graspmap" --object data/objects/duck/duck.yaml --gripper data/robots/up6/gripper.yaml --seed 1 \
  -o data/objects/duck/graspmap.csv
"$b/garrt-fit" data/objects/duck/graspmap.csv --min-quality 0.7 --seed 1 --min-weight 0.01 --max-iterations 2000 --object duck \
  -o data/objects/duck/density.json
