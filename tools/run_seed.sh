#!/usr/bin/env bash
# Sets urplan up on a Debian machine and runs the main job on the seed workspace:
# install the Debian packages, build, check the seed problem's start and goal (with their TCP
# poses), plan a certified collision-free path into out/, verify it as the controller will run
# it, export it as a verified URScript program (out/seed.script) and verify that program, then
# render it headless: PNG frames (out/frames/), an overview picture (out/seed.png) and, with
# ffmpeg, a video of the program (out/seed.mp4); plans, exports, verifies and renders the
# pick-and-place task (out/pick_place.*). Installs the Python package in the user site.
# Safe to run again: each step is a no-op when already done.
set -euo pipefail
cd "$(dirname "$0")/.."

bash tools/install_deps.sh
# Release at -O2 (RelWithDebInfo's code without its debug information, which costs build time).
# URPLAN_WERROR=ON in the environment (CI) makes warnings errors.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" \
  -DURPLAN_WERROR="${URPLAN_WERROR:-OFF}" >/dev/null
cmake --build build -j"$(nproc)"

# `import urplan` from any folder: the package (pyproject.toml) installed with Debian's pip into
# the user site of Debian's python3, offline, from the build above (Debian 12 marks its Python
# externally managed, so a user-site install says --break-system-packages; a venv made with
# --system-site-packages needs neither: python3 -m pip install --no-build-isolation .). Earlier
# setups wrote urplan.pth files instead; they are removed.
if [ -d build/python/urplan ]; then
  for py in /usr/bin/python3 "$(command -v python3 || true)"; do
    [ -n "$py" ] && [ -x "$py" ] || continue
    site="$("$py" -m site --user-site 2>/dev/null)" || continue
    rm -f "$site/urplan.pth"
  done
  echo "== /usr/bin/python3 -m pip install --user --no-build-isolation --no-index . (import urplan)" >&2
  URPLAN_BUILD_DIR="$PWD/build" /usr/bin/python3 -m pip install --quiet --user --no-build-isolation \
      --no-index --break-system-packages --force-reinstall --no-deps --no-warn-script-location \
      --root-user-action=ignore .
  (cd / && /usr/bin/python3 -c "import urplan, importlib.metadata as m; assert m.version('urplan') == urplan.__version__")
fi

problem=mjcf/problems/seed.json
echo "== urplan check --problem $problem" >&2
build/urplan check --problem "$problem"
echo "== urplan fk --problem $problem" >&2
build/urplan fk --problem "$problem"
mkdir -p out
echo "== urplan plan --problem $problem --out out/seed_trajectory.json --csv out/seed_path.csv" >&2
build/urplan plan --problem "$problem" --out out/seed_trajectory.json --csv out/seed_path.csv
echo "== urplan verify --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json" >&2
build/urplan verify --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json --problem "$problem"
echo "== urplan export --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json --out out/seed.script" >&2
build/urplan export --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json \
    --problem "$problem" --out out/seed.script
echo "== urplan verify --scene mjcf/scenes/seed_workspace.xml out/seed.script" >&2
build/urplan verify --scene mjcf/scenes/seed_workspace.xml out/seed.script --problem "$problem" >/dev/null
echo "== urplan play --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json --frames out/frames" >&2
rm -rf out/frames
build/urplan play --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json --frames out/frames
echo "== urplan play --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json --image out/seed.png" >&2
build/urplan play --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json \
    --image out/seed.png --width 1280 --height 720 --quiet >/dev/null
if command -v ffmpeg >/dev/null; then
  echo "== urplan play --scene mjcf/scenes/seed_workspace.xml out/seed.script --video out/seed.mp4" >&2
  build/urplan play --scene mjcf/scenes/seed_workspace.xml out/seed.script --video out/seed.mp4 \
      --quiet >/dev/null
fi
task=mjcf/tasks/pick_place.json
echo "== urplan task plan $task --out out/pick_place.json (a pick-and-place task: lines, gripper I/O, the part carried)" >&2
build/urplan task plan "$task" --out out/pick_place.json >/dev/null
echo "== urplan task export out/pick_place.json --out out/pick_place.script" >&2
build/urplan task export out/pick_place.json --out out/pick_place.script >/dev/null
echo "== urplan task verify out/pick_place.script --scene mjcf/scenes/pick_place.xml" >&2
build/urplan task verify out/pick_place.script --scene mjcf/scenes/pick_place.xml >/dev/null
if command -v ffmpeg >/dev/null; then
  echo "== urplan task play out/pick_place.json --video out/pick_place.mp4" >&2
  build/urplan task play out/pick_place.json --video out/pick_place.mp4 >/dev/null
fi
echo "== out/seed_path.csv (waypoints, radians)" >&2
cat out/seed_path.csv
echo "== out/seed.script (its start guard halts it unless the arm is at the start; check the arm with build/urplan status --host ROBOT_IP, send it with build/urplan send out/seed.script --host ROBOT_IP)" >&2
cat out/seed.script
