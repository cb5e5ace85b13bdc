#!/usr/bin/env bash
# Installs the build (build/ by default) into a temporary prefix, builds tests/cmake_consumer
# against the installed package (find_package(urplan)) and runs it on the UR5 model; also checks
# that the installed CLI and Python module run. Exit 0 when all of it works.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S tests/cmake_consumer -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" -j"$(nproc)" >/dev/null
"$work/consumer/consumer" mjcf/ur5.xml
"$work/prefix/bin/urplan" --version
if [ -d "$work/prefix/lib/python3/dist-packages/urplan" ]; then
  (cd / && PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
    "import urplan; print('python urplan', urplan.__version__, urplan.__file__); \
     p = urplan.load_problem(urplan.data.path('seed.json')); print('its models:', p.path)")
fi
echo "consumer_test: the installed package builds and runs a program"
