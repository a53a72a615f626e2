#!/usr/bin/env bash
# The whole chain mesh -> graspability map -> garrt-fit -> garrt-plan on meshes (docs/graspmap.md,
# "Any mesh"), from the repository root: scripts/docs/mesh_chain.sh [BUILD_DIR] (default: build).
#   1. the COLLADA duck of Debian's assimp-testmodels (data/objects/duck, make_duck.sh), 20 runs in
#      data/scenes/duck1.yaml with garrt-plan's defaults;
#   2. the mug through its mesh (data/objects/mug/mug_mesh.yaml: antipodal map on mug.obj, density
#      fitted to it) in env1, beside the parametric mug's own map and density in env1.
# Writes out/mesh_chain/ and prints one line per run set: solved, grasp success by the map, final
# grasps of quality >= 0.7 by the measure itself, median measure, median plan time.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
b=$build/tools
out=out/mesh_chain
mkdir -p "$out"

data/objects/duck/make_duck.sh "$build" || true   # exit 1: not converged (the density is written)
"$b/garrt-plan" data/scenes/duck1.yaml --runs 20 --seed 1 -q -o "$out/duck1.json"

"$b/garrt-graspmap" --object data/objects/mug/mug_mesh.yaml --gripper data/robots/up6/gripper.yaml --seed 1 -q \
  -o "$out/mug_mesh_map.csv"
"$b/garrt-fit" "$out/mug_mesh_map.csv" --min-quality 0.7 --seed 1 --min-weight 0.01 --max-iterations 2000 -q \
  -o "$out/mug_mesh_density.json" || true
sed -e "s#\.\./#$PWD/data/#g" -e "s/^name: .*/name: env1-mug-mesh/" \
    -e "s#model: .*mug.yaml#model: $PWD/data/objects/mug/mug_mesh.yaml#" \
    -e "s#density: .*#density: $PWD/$out/mug_mesh_density.json#" \
    -e "s#graspmap: .*#graspmap: $PWD/$out/mug_mesh_map.csv#" data/scenes/env1.yaml > "$out/env1-mug-mesh.yaml"
"$b/garrt-plan" "$out/env1-mug-mesh.yaml" --runs 20 --seed 1 -q -o "$out/env1-mug-mesh.json"
"$b/garrt-plan" data/scenes/env1.yaml --runs 20 --seed 1 -q -o "$out/env1.json"

/usr/bin/python3 - "$out"/duck1.json "$out"/env1-mug-mesh.json "$out"/env1.json <<'PY'
import json, statistics, sys
for path in sys.argv[1:]:
    runs = json.load(open(path))["runs"]
    ok = [r for r in runs if r["success"]]
    measure = [r["grade_measure"] for r in ok if r["grade_measure"] is not None]
    print(f"{path}: solved {len(ok)}/{len(runs)}, grasp success by the map {sum(r['grasp_success'] for r in runs)}/{len(runs)}, "
          f"measure >= 0.7 {sum(m >= 0.7 for m in measure)}/{len(runs)} (median {statistics.median(measure):.2f}), "
          f"median plan time {1000 * statistics.median(r['time_s'] for r in runs):.1f} ms")
PY
