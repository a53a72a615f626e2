#!/usr/bin/env bash
# Writes the scenes' mesh obstacles, from the repository root:
#   data/scenes/meshes/make_meshes.sh [BUILD_DIR]   (default: build)
# post.stl: a post of radius 30 mm and height 300 mm (a 32-gon prism), ASCII STL in millimetres.
set -euo pipefail
cd "$(dirname "$0")/../../.."
"${1:-build}/tools/garrt-mesh" --cylinder 0.03,0.30 --segments 32 --units mm -o data/scenes/meshes/post.stl
