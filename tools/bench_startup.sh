#!/usr/bin/env bash
# Process time of urplan plan, check and fk on the seed workspace with a cold and a warm model
# cache, beside a bare program that only calls mj_loadXML on the same scene (compiled here).
#   tools/bench_startup.sh [BUILD_DIR] [RUNS]
set -euo pipefail
build="${1:-build}"
runs="${2:-20}"
urplan="$build/urplan"
scene=mjcf/scenes/seed_workspace.xml
problem=mjcf/problems/seed.json
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export URPLAN_CACHE_DIR="$work/cache"
cat > "$work/bare.c" <<'C'
#include <mujoco/mujoco.h>
#include <stdio.h>
int main(int argc, char** argv) {
  char error[1000];
  mjModel* m = mj_loadXML(argv[1], NULL, error, sizeof error);
  if (!m) { fprintf(stderr, "%s\n", error); return 1; }
  mj_deleteModel(m);
  return 0;
}
C
cc -O2 "$work/bare.c" -o "$work/bare" -lmujoco
# Median wall time in milliseconds of `runs` runs of a command; `before` runs ahead of each.
median_ms() {
  local before="$1"; shift
  local times=()
  for _ in $(seq "$runs"); do
    eval "$before"
    local t0 t1
    t0=$(date +%s%N)
    "$@" > /dev/null 2>&1
    t1=$(date +%s%N)
    times+=($(( (t1 - t0) / 1000 )))
  done
  printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR]=$1} END {printf "%.1f", a[int((NR+1)/2)]/1000}'
}
clear_cache="rm -rf '$URPLAN_CACHE_DIR'"
bare=$(median_ms : "$work/bare" "$scene")
printf '%-34s %8s ms\n' "bare mj_loadXML program" "$bare"
row() {
  local name="$1"; shift
  local cold warm
  cold=$(median_ms "$clear_cache" "$@")
  "$@" > /dev/null 2>&1 || true
  warm=$(median_ms : "$@")
  printf '%-34s %8s ms cold %8s ms warm  (warm/bare %s)\n' "$name" "$cold" "$warm" \
    "$(awk -v w="$warm" -v b="$bare" 'BEGIN {printf "%.2f", w / b}')"
}
row "urplan plan (seed)" "$urplan" plan --problem "$problem" --out "$work/t.json"
row "urplan check (seed problem)" "$urplan" check --problem "$problem"
row "urplan fk (seed scene)" "$urplan" fk --scene "$scene" --q 0,0,0,0,0,0
nocache=$(median_ms : "$urplan" --no-cache fk --scene "$scene" --q 0,0,0,0,0,0)
printf '%-34s %8s ms\n' "urplan --no-cache fk" "$nocache"
