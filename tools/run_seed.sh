#!/usr/bin/env bash
# Sets urplan up on a Debian machine and runs the main job on the seed workspace:
# install the Debian packages, build, then check the seed problem's start and goal and print
# their TCP poses. Safe to run again: each step is a no-op when already done.
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$(nproc)"

problem=mjcf/problems/seed.json
echo "== urplan check --problem $problem" >&2
build/urplan check --problem "$problem"
echo "== urplan fk --problem $problem" >&2
build/urplan fk --problem "$problem"
