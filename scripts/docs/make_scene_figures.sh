#!/usr/bin/env bash
# Regenerates the pictures of docs/scenes.md (docs/img/scenes/*.svg) with garrt-scene: the five
# scenes at their start configuration, and the robot at one collision-free grasp in env1 (a rim
# grasp from above) and env5 (its only open approach, the handle from the side). The grasp joint
# values are IK solutions found by the candidate-grasp check of tests/scene/test_scene.cpp.
#   scripts/docs/make_scene_figures.sh            # uses build/tools/garrt-scene
#   GARRT_SCENE=build-x/tools/garrt-scene scripts/docs/make_scene_figures.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
tool=${GARRT_SCENE:-build/tools/garrt-scene}
out=docs/img/scenes
mkdir -p "$out"
for n in 1 2 3 4 5; do
  "$tool" "data/scenes/env$n.yaml" -o "$out/env$n.svg"
done
"$tool" data/scenes/env1.yaml --joints 0,7.98,-30.5,-180,51.52,-270 -o "$out/env1-rim-grasp.svg"
"$tool" data/scenes/env5.yaml --joints 17.78,23.76,-25.96,122.48,77.85,-219.03 -o "$out/env5-handle-grasp.svg"
