#!/usr/bin/env bash
# Writes mug.obj, the parametric mug (mug.yaml) as a mesh with two named parts, body and handle, at
# the tessellation of mug.yaml's `mesh:` section, for mug_mesh.yaml (the mug loaded as any mesh is).
#   data/objects/mug/make_mesh.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/../../.."
"${1:-build}/tools/garrt-mesh" --object data/objects/mug/mug.yaml -o data/objects/mug/mug.obj
