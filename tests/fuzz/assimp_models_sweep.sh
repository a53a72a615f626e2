#!/usr/bin/env bash
# Every file of Debian's assimp-testmodels (meshes nobody here wrote, the invalid ones included)
# through garrt-mesh --object: each must give exit 0 or 2 (a clear refusal), never a crash, an
# abort or a hang, within 120 s. Prints a line per file that does not, and a count per exit code.
#   tests/fuzz/assimp_models_sweep.sh [BUILD_DIR]   (default: build)
set -uo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-build}/tools/garrt-mesh"
models=/usr/share/assimp/models
[[ -d $models ]] || { echo "$models missing: install assimp-testmodels (scripts/install-deps)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A count
bad=0
while IFS= read -r -d '' f; do
  printf 'format: garrt-object\nversion: 1\ntype: mesh\nmesh: "%s"\nunits: mm\n' "$f" > "$work/o.yaml"
  timeout 120 "$bin" --object "$work/o.yaml" -o "$work/x.obj" > /dev/null 2> "$work/err"
  rc=$?
  count[$rc]=$(( ${count[$rc]:-0} + 1 ))
  if [[ $rc != 0 && $rc != 2 ]]; then
    bad=$((bad + 1))
    echo "exit $rc: $f: $(head -c 200 "$work/err")"
  fi
done < <(find "$models" -type f -print0 | sort -z)
for rc in "${!count[@]}"; do echo "exit $rc: ${count[$rc]} files"; done
exit $(( bad > 0 ))
