#!/usr/bin/env bash
# Regenerates the mug's grasp-affordance densities from its graspability maps (docs/graspmap.md):
# garrt-fit on the grasps of quality >= 0.7 (the thesis's success threshold), seed 1, the default
# sampler and stopping rule (split-merge moves, --iterations auto: split-R-hat < 1.01 and ESS >= 100).
# Components down to 1 % of the grasps are kept (the default drops those under 5 %): the rich map has
# 27 grasp families of under 4 % each.
#   data/objects/mug/make_density.sh                    # uses build/tools/garrt-fit
#   GARRT_FIT=build-x/tools/garrt-fit data/objects/mug/make_density.sh
# density.json is what the scenes name; density_rich.json is fitted to the richer map (from above too).
set -euo pipefail
cd "$(dirname "$0")/../../.."
fit=${GARRT_FIT:-build/tools/garrt-fit}
"$fit" data/objects/mug/graspmap.csv --min-quality 0.7 --seed 1 --min-weight 0.01 --object mug \
  -o data/objects/mug/density.json
"$fit" data/objects/mug/graspmap_rich.csv --min-quality 0.7 --seed 1 --min-weight 0.01 --object mug \
  -o data/objects/mug/density_rich.json
