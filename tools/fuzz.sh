#!/usr/bin/env bash
# Runs each libFuzzer target for SECONDS (default 60) from seed corpora made of the project's own
# files: problem JSON, a planned trajectory and its exported program, the seed scene's obstacles
# as CSV and JSON, the MJCF scenes. Builds build-asan (clang, ASan + UBSan, -DURPLAN_FUZZ=ON)
# first. Two targets run at a time (FUZZ_JOBS=N for another number). Fails, naming the crashing input, when a target finds one:
# copy it into tests/fuzz/regressions/TARGET/ once fixed.
#   tools/fuzz.sh [SECONDS] [TARGET...]   (targets: problem trajectory urscript obstacles scene rtde secondary)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(problem trajectory urscript obstacles scene rtde secondary)
build=build-asan

if [ ! -x "$build/fuzz_problem" ] || [ -n "${URPLAN_REBUILD:-}" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DURPLAN_FUZZ=ON \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1" > /dev/null
fi
cmake --build "$build" -j"$(nproc)" > "$build/urplan-build.log" 2>&1 || { tail -30 "$build/urplan-build.log"; exit 1; }

# The seed corpora.
corpus="$build/fuzz-corpus"
mkdir -p "$corpus"/{problem,trajectory,urscript,obstacles,scene,rtde,secondary}
cp mjcf/problems/*.json mjcf/problems/generated/*.json tests/data/*.json "$corpus/problem/"
cp mjcf/scenes/*.xml mjcf/problems/generated/*.xml mjcf/ur5.xml "$corpus/scene/"
for d in problem trajectory urscript obstacles scene rtde secondary; do
  [ -d "tests/fuzz/regressions/$d" ] && cp tests/fuzz/regressions/$d/* "$corpus/$d/" 2>/dev/null || true
done
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$build/urplan" plan --problem mjcf/problems/seed.json --out "$tmp/seed.json" > /dev/null 2>&1
"$build/urplan" export --scene mjcf/scenes/seed_workspace.xml "$tmp/seed.json" \
  --out "$tmp/seed.script" > /dev/null 2>&1
"$build/urplan" export --scene mjcf/scenes/seed_workspace.xml "$tmp/seed.json" --one-way --r 0 \
  --out "$tmp/one_way.script" > /dev/null 2>&1
cp "$tmp/seed.json" "$corpus/trajectory/"
cp "$tmp/seed.script" "$tmp/one_way.script" "$corpus/urscript/"
"$build/urplan" scene export mjcf/scenes/seed_workspace.xml --out "$tmp/seed.csv" > /dev/null
"$build/urplan" scene export mjcf/scenes/seed_workspace.xml --format json \
  --out "$tmp/seed_obs.json" > /dev/null
# The obstacles target reads its first byte as the file's kind: 0 .csv, 1 .json, 2 sniffed.
{ printf '\000'; cat "$tmp/seed.csv"; } > "$corpus/obstacles/seed.csv"
{ printf '\001'; cat "$tmp/seed_obs.json"; } > "$corpus/obstacles/seed.json"
{ printf '\002'; cat "$tmp/seed.csv"; } > "$corpus/obstacles/seed.txt"

run() {
  local t="$1" seconds="$2" build="$3" corpus="$4"
  mkdir -p "$build/fuzz-artifacts/$t"
  if "$build/fuzz_$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/$t/" \
      "$corpus/$t" > "$build/fuzz-$t.log" 2>&1; then
    echo "fuzz $t: $(grep -E 'stat::number_of_executed_units' "$build/fuzz-$t.log" | awk '{print $2}') runs in ${seconds} s, corpus $(ls "$corpus/$t" | wc -l), no failure"
  else
    echo "fuzz $t: FAILED; see $build/fuzz-$t.log and $build/fuzz-artifacts/$t/"
    grep -E "ERROR|SUMMARY|Test unit written" "$build/fuzz-$t.log" | head -5
    return 1
  fi
}
export -f run
printf '%s\n' "${targets[@]}" | xargs -P "${FUZZ_JOBS:-2}" -I{} bash -c 'run "$@"' _ {} "$seconds" "$build" "$corpus"
