#!/usr/bin/env bash
# Pictures of docs/planning.md: the robot at the end of a representative GA-RRT run of each scene,
# with the TCP's path, drawn by garrt-scene --path from the results scripts/demo wrote (out/demo/plan).
#   scripts/demo && scripts/docs/make_planning_figures.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
tool=${GARRT_SCENE:-build/tools/garrt-scene}
mkdir -p docs/img/planning
for t in env1 env2 env3 env4 env5-rich; do
  scene=${t%-rich}
  "$tool" "data/scenes/$scene.yaml" --path "out/demo/plan/$t.json" -q -o "docs/img/planning/$t.svg"
done
