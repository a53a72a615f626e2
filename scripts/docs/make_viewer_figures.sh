#!/usr/bin/env bash
# Regenerates the viewer screenshots of docs/viewer.md and docs/stroke.md (docs/img/viewer/*.png):
# the five scenes, the mug's graspability map and density, 20 planned runs in env4, and the stroke
# groups' final wrist poses with their densities. Pages are made by garrt-view, shot in headless
# Chromium by scripts/docs/viewer_shot.mjs (puppeteer-core from the build's npm ci).
#   scripts/docs/make_viewer_figures.sh        # uses build/ (GARRT_BUILD_DIR to change)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${GARRT_BUILD_DIR:-build}
tools=$build/tools
modules=$build/web/viewer/npm/node_modules
out=docs/img/viewer
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
shot() { node scripts/docs/viewer_shot.mjs --node-modules "$modules" "$@"; }
view() { "$tools/garrt-view" -q "$@"; }

# The five scenes at their start configuration.
for n in 1 2 3 4 5; do
  view "data/scenes/env$n.yaml" -o "$work/env$n.html"
  shot "$work/env$n.html" --png "$out/env$n.png"
done

# The mug's standard map (2400 graded grasps) and the density fitted to it (1000 samples).
view --object data/objects/mug/mug.yaml --graspmap data/objects/mug/graspmap.csv -o "$work/mug-map.html"
shot "$work/mug-map.html" --png "$out/mug-graspmap.png"
view --object data/objects/mug/mug.yaml --density data/objects/mug/density.json -n 1000 --seed 1 -o "$work/mug-density.html"
shot "$work/mug-density.html" --png "$out/mug-density.png"

# GA-RRT in env4: 20 runs; the first successful run half-way, and at its goal zoomed in and seen
# from the robot's side (the handle faces the robot) with the robot hidden.
"$tools/garrt-plan" data/scenes/env4.yaml --runs 20 --seed 1 -q -o "$work/env4.json"
view data/scenes/env4.yaml --density data/objects/mug/density.json -n 1000 --seed 1 --path "$work/env4.json" \
     -o "$work/env4-plan.html"
shot "$work/env4-plan.html" --time 0.5 --png "$out/env4-plan-half.png"
shot "$work/env4-plan.html" --time 1 --zoom --orbit -128 --hide samples,robot --png "$out/env4-plan-goal.png"

# Stroke groups (docs/stroke.md): the report's accepted final wrist poses per group, refitted by
# garrt-fit with the report's settings, its assignments coloured by cluster, and the density.
"$tools/garrt-stroke" data/recordings/recordings.csv --targets data/recordings/targets.csv -o "$work/report" \
    --seed 1 --iterations 2000 --chains 4 --kappa-prior 5,4.7 --mean-prior data --moves gibbs -q
python3 - "$work" > "$work/groups.txt" <<'PY'
import csv, sys
work = sys.argv[1]
rows = list(csv.DictReader(l for l in open(f"{work}/report/trials.csv") if not l.startswith("#")))
cols = ["x", "y", "z", "qw", "qx", "qy", "qz", "subject", "group", "affected_side", "target", "trial"]
for group in sorted({r["group"] for r in rows}):
    with open(f"{work}/{group}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        w.writerows([r[c] for c in cols] for r in rows if r["group"] == group and r["accepted"] == "1")
    print(group)
PY
for group in $(cat "$work/groups.txt"); do
  "$tools/garrt-fit" "$work/$group.csv" -o "$work/$group.json" --assignments "$work/$group-assign.csv" \
      --seed 1 --iterations 2000 --chains 4 --kappa-prior 5,4.7 --mean-prior data --moves gibbs -q
  view --poses "$work/$group-assign.csv" --colour-by cluster --density "$work/$group.json" -n 0 \
       --title "stroke cohort (synthetic): $group, final wrist poses by cluster" -o "$work/stroke-$group.html"
  shot "$work/stroke-$group.html" --png "$out/stroke-$group-clusters.png"
  view --poses "$work/$group-assign.csv" --colour-by target --density "$work/$group.json" -n 0 \
       --title "stroke cohort (synthetic): $group, final wrist poses by target" -o "$work/stroke-$group-target.html"
  shot "$work/stroke-$group-target.html" --hide ellipsoids --png "$out/stroke-$group-targets.png"
done
echo "make_viewer_figures: wrote $out"
