#!/usr/bin/env bash
# Installs urplan's build and run-time dependencies from Debian's packages.
# Idempotent: does nothing (and needs no root) when everything is present.
#   tools/install_deps.sh         what urplan needs to build, run and test
#   tools/install_deps.sh --dev   also clang's sanitizers and libFuzzer (tools/sanitize.sh,
#                                 tools/fuzz.sh) and GNU time (tools/bench_limits.sh)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libmujoco-dev        # MuJoCo 2.2.2: models, kinematics, collision queries
  libeigen3-dev        # linear algebra
  nlohmann-json3-dev   # JSON in and out
  libcli11-dev         # command-line parsing
  libnanoflann-dev     # k-d tree for nearest neighbours in the planners
  libmd-dev            # SHA-256 for the export header, verification stamp and model cache
  libsodium-dev        # the model cache's MAC (keyed BLAKE2b) and the user's cache key
  libtinyxml2-dev      # reading MJCF for scene editing (the XML library MuJoCo uses)
  liburdfdom-dev       # reading URDF robots (scene new --robot X.urdf)
  libconsole-bridge-dev  # urdfdom's messages, kept as notes
  libyaml-cpp-dev      # reading MoveIt planning scenes and requests (YAML)
  libqhull-dev         # convex pieces of collision meshes (urplan model decompose)
  libompl-dev          # OMPL planners side by side in the benchmark (optional in the build)
  gnuplot-nox          # benchmark plots (PNG)
  libegl-dev libegl-mesa0 libgl-dev  # headless rendering (EGL, Mesa's surfaceless platform)
  libpng-dev           # PNG frames and pictures
  ffmpeg               # MP4 video of a playback
  libgtest-dev libgmock-dev          # tests
  python3-dev pybind11-dev           # the Python module urplan (optional in the build)
  python3-numpy python3-pytest       # its arrays, its tests
  python3-pip python3-venv           # installing it as a package (pip install), its venv test
  python3-mypy                       # checking its type stubs (python/tests/test_typing.py)
  python3-distributed                # urplan.distributed: sweeps on Dask's scheduler (its tests)
)
if [ "${1:-}" = "--dev" ]; then
  packages+=(
    clang libclang-rt-14-dev  # ASan, UBSan, TSan and libFuzzer runtimes
    clang-format              # tools/check_format.sh (.clang-format)
    time bc                   # peak memory in tools/bench_limits.sh
  )
elif [ -n "${1:-}" ]; then
  echo "usage: tools/install_deps.sh [--dev]" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present" >&2
  exit 0
fi

echo "install_deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install_deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
