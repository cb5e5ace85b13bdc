#!/usr/bin/env python3
"""How much a plan costs from Python: urplan.plan against the same planning in C++.

The scene is loaded once; then seeds 1..N are planned on the seed problem (rrt-connect), and for
each call the wall time in Python (perf_counter around urplan.plan: argument conversion, the
GIL released and taken back, the Trajectory made) is set beside the time the C++ planning call
measured itself (Trajectory.total_ms: PlanPath from start to end). For reference the command
line's `urplan bench plan` plans the same seeds in C++ alone (a process of its own), in rounds
interleaved with Python's so that a shared machine's load falls on both alike.

    python3 python/bench_plan.py [--runs 50] [--rounds 3] [--problem P] [--binary build/urplan]

Not a test: timings on a shared machine vary; run it and read the figures.
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build" / "python"))  # the build's module unless one is on the path

import urplan  # noqa: E402


def quantile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def cli_median(binary, args):
    """`urplan bench plan`'s median total time: the same planner and seeds, C++ alone."""
    proc = subprocess.run([str(binary), "bench", "plan", "--problem", args.problem,
                           "--planners", args.planner, "--runs", str(args.runs),
                           "--time-limit", str(args.time_limit), "--json"],
                          capture_output=True, text=True, check=True)
    doc = json.loads(proc.stdout)
    record = doc[0] if isinstance(doc, list) else doc.get("results", [doc])[0]
    return record["median_ms"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=50, help="seeds 1..RUNS per round")
    parser.add_argument("--rounds", type=int, default=3,
                        help="rounds of (urplan bench plan, then Python), interleaved so that "
                             "a shared machine's load falls on both alike")
    parser.add_argument("--problem", default=str(ROOT / "mjcf" / "problems" / "seed.json"))
    parser.add_argument("--planner", default="rrt-connect")
    parser.add_argument("--time-limit", type=float, default=5.0)
    parser.add_argument("--binary", default=str(ROOT / "build" / "urplan"))
    args = parser.parse_args()
    binary = pathlib.Path(args.binary)

    t0 = time.perf_counter()
    problem = urplan.load_problem(args.problem)
    load_ms = (time.perf_counter() - t0) * 1e3
    urplan.plan(problem.scene, problem.start, problem.goal, planner=args.planner, seed=1,
                time_limit=args.time_limit)  # warm-up: first-use costs, numpy's import
    start, goal = problem.start, problem.goal

    wall, inner, cli, solved = [], [], [], 0
    print(f"problem {args.problem}, planner {args.planner}, seeds 1..{args.runs}, "
          f"{args.rounds} rounds; scene loaded once in {load_ms:.1f} ms")
    for round_ in range(args.rounds):
        if binary.exists():
            cli.append(cli_median(binary, args))
        round_wall, round_inner = [], []
        for seed in range(1, args.runs + 1):
            t0 = time.perf_counter()
            traj = urplan.plan(problem.scene, start, goal, planner=args.planner, seed=seed,
                               time_limit=args.time_limit)
            round_wall.append((time.perf_counter() - t0) * 1e3)
            round_inner.append(traj.total_ms)
            solved += traj.status == "solved"
        wall += round_wall
        inner += round_inner
        line = (f"round {round_ + 1}: urplan.plan median {statistics.median(round_wall):.3f} ms "
                f"(C++ inside it {statistics.median(round_inner):.3f} ms)")
        if cli:
            line += f", urplan bench plan median {cli[-1]:.3f} ms"
        print(line)
    overhead = [w - i for w, i in zip(wall, inner)]

    print(f"{solved} of {len(wall)} plans solved")
    print(f"{'':34s}{'median':>10s}{'p90':>10s}{'mean':>10s}  [ms]")
    for name, values in (("urplan.plan, Python wall time", wall),
                         ("the same calls, C++ total_ms", inner),
                         ("Python overhead per call", overhead)):
        print(f"{name:34s}{statistics.median(values):10.3f}{quantile(values, 0.9):10.3f}"
              f"{statistics.fmean(values):10.3f}")
    median_ratio = statistics.median(wall) / statistics.median(inner)
    mean_ratio = statistics.fmean(wall) / statistics.fmean(inner)
    print(f"Python / C++, the same calls: median {median_ratio:.3f}, mean {mean_ratio:.3f}")
    if cli:
        rounds = ", ".join(f"{c:.3f}" for c in cli)
        print(f"urplan bench plan medians per round: {rounds} ms; Python median / their median: "
              f"{statistics.median(wall) / statistics.median(cli):.3f}")
    else:
        print(f"({binary} not found: no command-line comparison)")


if __name__ == "__main__":
    main()
