#!/usr/bin/env bash
# Makes the pages the browser test opens: env1 and env4 with the mug's density, a few planned
# runs and (env1) the graspability map.
#   make_pages.sh GARRT_VIEW GARRT_PLAN DATA_DIR OUT_DIR
set -euo pipefail
view=$1 plan=$2 data=$3 out=$4
mkdir -p "$out"
for env in env1 env4; do
  "$plan" "$data/scenes/$env.yaml" --runs 3 --seed 1 -q -o "$out/$env.json"
done
"$view" "$data/scenes/env1.yaml" --density "$data/objects/mug/density.json" -n 300 --seed 1 \
        --graspmap "$data/objects/mug/graspmap.csv" --path "$out/env1.json" -q -o "$out/env1.html"
"$view" "$data/scenes/env4.yaml" --density "$data/objects/mug/density.json" -n 300 --seed 1 \
        --path "$out/env4.json" -q -o "$out/env4.html"
echo "make_pages: wrote $out/env1.html $out/env4.html"
