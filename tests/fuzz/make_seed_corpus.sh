#!/usr/bin/env bash
# Writes the seed inputs of the fuzz corpora (tests/fuzz/corpus/<target>/seed-*) from the shipped
# data. scripts/fuzz adds what libFuzzer finds beside them (merged, so each input adds coverage).
set -euo pipefail
cd "$(dirname "$0")/../.."
c=tests/fuzz/corpus
mkdir -p $c/{density_json,scene_yaml,results_json,object_yaml,mesh_file,gripper_yaml,urdf,recordings_csv,targets_csv}
for f in data/synthetic/*.json data/objects/mug/density.json; do cp "$f" "$c/density_json/seed-$(basename "$f")"; done
for f in data/scenes/*.yaml; do cp "$f" "$c/scene_yaml/seed-$(basename "$f")"; done
cp data/objects/mug/mug.yaml $c/object_yaml/seed-mug.yaml
cp data/objects/box/box.yaml $c/object_yaml/seed-box.yaml
# Mesh files: the first byte picks the format (low bits 0 STL, 1 OBJ, 2 PLY; bit 2: must be closed).
{ printf '\004'; cat data/objects/box/box.stl; } > $c/mesh_file/seed-box-closed.stl
{ printf '\001'; cat data/objects/mug/mug.obj; } > $c/mesh_file/seed-mug.obj
cp data/robots/up6/gripper.yaml $c/gripper_yaml/seed-gripper.yaml
cp data/robots/up6/up6.urdf $c/urdf/seed-up6.urdf
cp data/robots/ur5/ur5.urdf $c/urdf/seed-ur5.urdf
cp data/recordings/targets.csv $c/targets_csv/seed-targets.csv
# The header, the first trial's rows and a few of the next (the whole file is 213,000 lines).
head -n 400 data/recordings/recordings.csv > $c/recordings_csv/seed-recordings-head.csv
# A results file in env1 (the path is the one the fuzz target loads), two runs, one successful.
cat > $c/results_json/seed-env1.json <<'JSON'
{"format": "garrt-plan-results", "version": 1, "scene": "env1.yaml", "scene_name": "env1",
 "runs": [{"success": false, "path": []},
          {"success": true, "path": [[0, 0, 0, 0, -90, 0], [10, 20, 0, 0, -80, 0], [20, 25, 0, 0, -70, 0]]}]}
JSON
echo "seed corpora written under $c"
