#!/usr/bin/env bash
# Build-time benchmark: a cold full Release build (ccache off, every default target: library,
# tools, tests, benchmarks) and the incremental rebuild after touching one motion header, for one
# or more source trees, one after the other on the same machine. Prints wall time, CPU time
# (user + sys, less sensitive to other load on a shared machine) and the number of build steps.
#   bench/build_time.sh TREE [TREE...]      e.g. bench/build_time.sh /tmp/garrt-old .
# Each TREE gets a fresh build-time/ folder inside it (removed first).
set -euo pipefail
header=${GARRT_TOUCH_HEADER:-include/garrt/motion/recording.hpp}
printf '%-28s %-12s %9s %9s %7s\n' tree build wall_s cpu_s steps
for tree in "$@"; do
  tree=$(realpath "$tree")
  dir="$tree/build-time"
  rm -rf "$dir"
  (cd "$tree" && CCACHE_DISABLE=1 cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null)
  measure() {  # label
    local out times
    out=$(mktemp)
    # bash's time keyword: wall, and user + sys of ninja and every compiler it ran.
    times=$( { TIMEFORMAT='%R %U %S'; time CCACHE_DISABLE=1 ninja -C "$dir" -j "$(nproc)" >"$out" 2>&1; } 2>&1 )
    read -r wall user sys <<<"$times"
    printf '%-28s %-12s %9.1f %9.1f %7d\n' "$(basename "$tree")" "$1" "$wall" "$(echo "$user + $sys" | bc)" \
      "$(grep -c '^\[' "$out" || true)"
    rm -f "$out"
  }
  measure full
  touch "$tree/$header"
  measure "touch $(basename "$header")"
  rm -rf "$dir"
done
