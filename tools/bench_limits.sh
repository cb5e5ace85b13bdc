#!/usr/bin/env bash
# Large inputs: a 1000-capsule scene (check, plan, verify, scene list, play one picture) and a
# trajectory of 10^5 waypoints (verify, export, play one picture). Prints wall time and peak
# resident memory (GNU time) per command.
#   tools/bench_limits.sh [BUILD_DIR]   (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
urplan="$PWD/$build/urplan"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
measure() {  # NAME COMMAND...
  local name="$1"
  shift
  local rc=0
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
  read -r wall kib < <(tail -1 "$tmp/time")
  printf '%-34s exit %d  %7.2f s  peak RSS %7.1f MiB\n' "$name" "$rc" "$wall" "$(echo "$kib / 1024" | bc -l)"
}

# 1000 capsules: the seed workspace's 9 and 991 posts (1 cm radius, 40 cm tall) on rings 1.2 to
# 2.8 m from the base, beyond the arm's reach, so the seed problem stays solvable while every
# check still has 1000 obstacles to consider.
awk 'BEGIN {
  pi = atan2(0, -1); n = 0
  for (ring = 0; n < 991; ++ring) {
    r = 1.2 + 0.08 * ring; k = int(2 * pi * r / 0.1)
    for (i = 0; i < k && n < 991; ++i) {
      a = 2 * pi * i / k; ++n
      printf "post_%d,%.4f,%.4f,0.0,%.4f,%.4f,0.4,0.01\n", n - 1, r * cos(a), r * sin(a), r * cos(a), r * sin(a)
    }
  }
}' > "$tmp/posts.csv"
scene="$tmp/big.xml"
"$urplan" scene import mjcf/scenes/seed_workspace.xml "$tmp/posts.csv" --out "$scene" > /dev/null
sed -e "s|\"scene\": *\"[^\"]*\"|\"scene\": \"$scene\"|" mjcf/problems/seed.json > "$tmp/big_problem.json"
problem="$tmp/big_problem.json"
echo "1000-capsule scene: $("$urplan" scene list "$scene" --json | grep -c '"radius"') obstacles, $(( $(wc -c < "$scene") / 1024 )) KiB"
measure "scene list (1000 capsules)" "$urplan" scene list "$scene"
measure "check start (1000 capsules)" "$urplan" check --problem "$problem"
measure "plan rrt-connect (1000 capsules)" "$urplan" plan --problem "$problem" --out "$tmp/big.json"
if [ -f "$tmp/big.json" ]; then
  measure "verify (1000 capsules)" "$urplan" verify --scene "$scene" "$tmp/big.json"
  measure "export (1000 capsules)" "$urplan" export --scene "$scene" "$tmp/big.json" --out "$tmp/big.script"
  measure "play --image (1000 capsules)" "$urplan" play --scene "$scene" "$tmp/big.json" --image "$tmp/big.png" --quality fast
fi
measure "bench checker (1000 capsules)" "$urplan" bench checker --scene "$scene" --configs 2000 --seconds 1

# 10^5 waypoints: the seed path, resampled finely (every waypoint on the planned segments).
"$urplan" plan --problem mjcf/problems/seed.json --out "$tmp/seed.json" --csv "$tmp/seed.csv" > /dev/null 2>&1
awk -F, -v n=100000 '
  { for (j = 1; j <= 6; ++j) q[NR, j] = $j; rows = NR }
  END {
    printf "{\"format\": \"urplan-trajectory\", \"version\": 1, \"points\": [\n"
    per = int((n - 1) / (rows - 1)); count = 0
    for (i = 1; i < rows; ++i) {
      k_end = (i == rows - 1) ? n - 1 - count : per
      for (k = 0; k < k_end; ++k) {
        t = k / k_end
        printf "{\"positions\": ["
        for (j = 1; j <= 6; ++j) printf "%s%.17g", (j > 1 ? ", " : ""), q[i, j] + t * (q[i + 1, j] - q[i, j])
        printf "]},\n"
        ++count
      }
    }
    printf "{\"positions\": ["
    for (j = 1; j <= 6; ++j) printf "%s%.17g", (j > 1 ? ", " : ""), q[rows, j]
    printf "]}\n]}\n"
  }' "$tmp/seed.csv" > "$tmp/dense.json"
echo "10^5-waypoint trajectory: $(grep -c positions "$tmp/dense.json") points, $(( $(wc -c < "$tmp/dense.json") / 1024 )) KiB"
measure "verify (10^5 waypoints)" "$urplan" verify --scene mjcf/scenes/seed_workspace.xml "$tmp/dense.json"
measure "export (10^5 waypoints)" "$urplan" export --scene mjcf/scenes/seed_workspace.xml "$tmp/dense.json" --out "$tmp/dense.script"
measure "verify program (10^5 movej)" "$urplan" verify --scene mjcf/scenes/seed_workspace.xml "$tmp/dense.script"
measure "play --image (10^5 waypoints)" "$urplan" play --scene mjcf/scenes/seed_workspace.xml "$tmp/dense.json" --image "$tmp/dense.png" --quality fast
