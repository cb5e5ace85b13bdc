#!/usr/bin/env bash
# The test suite under the sanitizers.
#   tools/sanitize.sh        build-asan (clang, AddressSanitizer + UndefinedBehaviorSanitizer,
#                            with the fuzz targets) and the test suite in it
#   tools/sanitize.sh tsan   build-tsan (ThreadSanitizer) and the threaded tests: the bench
#                            suite with --threads 2, two checkers on one scene, the planner
#                            seeds on two threads, playback (the PNG encoder thread)
# Any sanitizer report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-asan}"
jobs="$(nproc)"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
case "$mode" in
  asan)
    build=build-asan
    [ -f "$build/CMakeCache.txt" ] || CC=clang CXX=clang++ cmake -S . -B "$build" -DURPLAN_FUZZ=ON -DURPLAN_WERROR="${URPLAN_WERROR:-OFF}" \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1" > /dev/null
    cmake --build "$build" -j"$jobs" > "$build/urplan-build.log" 2>&1 || { tail -30 "$build/urplan-build.log"; exit 1; }
    export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
    export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
    # All but the report's RRT over many seeds (PlannerOnSeed.*/Rrt: up to 20 s a seed in the
    # plain build, past its time limits at ASan's speed); Planner.ReportRrtSolvesAShortProblem
    # runs RRT there instead.
    # Also left out: the twenty-seed end-to-end plans on users' arms (UserArmsProblem.PlansTwenty
    # Seeds*, UrdfPlanning.*: 80 + 40 plans, each verified and exported through the CLI, minutes at
    # ASan's speed); the same code runs under ASan in the seed-problem planner tests, and the
    # distance tests (GeomDistance*, CertifyProperty*) run with fewer cases.
    # And the shared MoveIt robot's end-to-end runs (MoveItE2e*: its meshes planned, verified and
    # benched through the CLI, 110 s a scenario at ASan's speed where ../shared is present;
    # ConvexPiecesShared.*: its twenty meshes decomposed four times); the same import, request,
    # plan, verify and decomposition code runs under ASan on the project's own fixtures
    # (MoveItScene.*, MoveItRequestTest.*, BenchMoveIt.*, ConvexPieces.*).
    skip='PlannerOnSeed\.(SolvesTwentySeeds|SameSeedSamePath).*/Rrt( |$)|UserArmsProblem\.PlansTwentySeeds|UrdfPlanning\.|MoveItE2e|ConvexPiecesShared'
    # Tests whose urplan runs open an EGL context run second, with ASan and UBSan but without
    # LeakSanitizer: its leak check at exit stops the world with ptrace, and beside Mesa llvmpipe's
    # worker threads the tracer itself crashes ("Tracer caught signal 11 ... LeakSanitizer has
    # encountered a fatal error", exit 1), more often the more loaded the machine is (CI saw
    # Play.VideoWhenFfmpegIsInstalled and Play.DynamicPlayback... fail twice in a row, and
    # MujocoHandlers.PlayReportsInternalErrorWithStatus3 once). Every test whose CLI plays or
    # renders belongs here (TaskPlay. and MoveItE2eRender. match 'Play\.' and 'Render\.').
    egl='Play\.|Render\.|EglContext\.|UserArmsRender\.|Interrupt\.Playback|/play_|MujocoHandlers\.Play'
    ctest --test-dir "$build" -j"$jobs" --output-on-failure --timeout 600 -E "$skip|$egl"
    ASAN_OPTIONS="detect_leaks=0:abort_on_error=0" \
      ctest --test-dir "$build" -j"$jobs" --output-on-failure --timeout 600 -R "$egl" -E "$skip"
    ;;
  tsan)
    build=build-tsan
    [ -f "$build/CMakeCache.txt" ] || CC=clang CXX=clang++ cmake -S . -B "$build" -DURPLAN_TSAN=ON -DURPLAN_WERROR="${URPLAN_WERROR:-OFF}" > /dev/null
    cmake --build "$build" -j"$jobs" > "$build/urplan-build.log" 2>&1 || { tail -30 "$build/urplan-build.log"; exit 1; }
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tools/tsan.supp"
    ctest --test-dir "$build" -j1 --output-on-failure --timeout 900 -R 'Bench|CheckerThreads|PlannerOnSeed.SolvesTwentySeeds.*/RrtConnect|Interrupt|Play\.|Render\.'
    ;;
  *)
    echo "usage: tools/sanitize.sh [asan|tsan]" >&2
    exit 2
    ;;
esac
