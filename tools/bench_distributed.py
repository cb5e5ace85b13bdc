#!/usr/bin/env python3
"""Throughput of one sweep (the whole call's wall time: reading the problems, the runs, each
problem's checker costs, the files; for Dask, with its LocalCluster already started) with
urplan bench --threads 1 and 2 and with urplan.distributed on a
LocalCluster of 1 and 2 worker processes, in one run on this machine; and the per-task overhead
of Dask (the distributed sweep's seconds beyond bench's at the same parallelism, per run).

    PYTHONPATH=build/python python3 tools/bench_distributed.py [--suite mjcf/problems]
        [--planners rrt-connect] [--runs 20] [--runs-per-task 10]

Prints the figures (a benchmark: nothing is asserted)."""

import argparse
import json
import logging
import os
import subprocess
import sys
import tempfile
import time

import distributed

import urplan.distributed as ud

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--suite", default=os.path.join(SOURCE, "mjcf", "problems"))
    parser.add_argument("--planners", default="rrt-connect")
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--runs-per-task", type=int, default=10)
    parser.add_argument("--urplan", default=os.path.join(SOURCE, "build", "urplan"))
    args = parser.parse_args()
    planners = args.planners.split(",")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for threads in (1, 2):
            out = os.path.join(tmp, "bench%d" % threads)
            t0 = time.monotonic()
            proc = subprocess.run([args.urplan, "bench", "--suite", args.suite, "--planners",
                                   args.planners, "--runs", str(args.runs), "--threads",
                                   str(threads), "--time-limit", "900", "--no-plots", "--out",
                                   out], capture_output=True, text=True, check=True)
            wall = time.monotonic() - t0
            summary = json.loads(proc.stdout)
            rows.append(("urplan bench --threads %d" % threads, summary["runs"], wall, None, out))
        for workers in (1, 2):
            out = os.path.join(tmp, "dask%d" % workers)
            t0 = time.monotonic()
            with distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                          processes=True, host="127.0.0.1",
                                          dashboard_address=None,
                                          silence_logs=logging.ERROR) as cluster, \
                    distributed.Client(cluster) as client:
                started = time.monotonic() - t0
                t1 = time.monotonic()
                summary = ud.bench(out=out, suites=[args.suite], planners=planners,
                                   runs=args.runs, time_limit=900, no_plots=True, client=client,
                                   runs_per_task=args.runs_per_task)
                wall = time.monotonic() - t1
                # Again on the same workers, which have imported urplan and compiled the scenes.
                t1 = time.monotonic()
                ud.bench(out=out + "-warm", suites=[args.suite], planners=planners,
                         runs=args.runs, time_limit=900, no_plots=True, client=client,
                         runs_per_task=args.runs_per_task)
                warm = time.monotonic() - t1
            rows.append(("urplan.distributed, %d worker%s" % (workers, "s" * (workers > 1)),
                         summary["runs"], wall, started, out))
            rows.append(("  again, workers warm", summary["runs"], warm, None, out))
        with open(os.path.join(rows[0][4], "results.json")) as f:
            doc = json.load(f)
        calls = [r["total_ms"] for res in doc["results"] for r in res["runs_detail"]]
        mean_ms = sum(calls) / max(len(calls), 1)
    print("sweep: %s, planners %s, %d runs each, %d a Dask task; mean whole call %.2f ms "
          "(bench --threads 1)" % (os.path.relpath(args.suite, SOURCE), args.planners, args.runs,
                                   args.runs_per_task, mean_ms))
    print("%-34s %6s %10s %10s %12s" % ("", "runs", "seconds", "runs/s", "cluster s"))
    for name, runs, seconds, started, _ in rows:
        print("%-34s %6d %10.2f %10.1f %12s" % (name, runs, seconds, runs / seconds,
                                               "" if started is None else "%.2f" % started))
    for k in (1, 2):
        bench_s, dask_s, runs = rows[k - 1][2], rows[2 * k][2], rows[k - 1][1]
        warm_s = rows[2 * k + 1][2]
        print("%d: warm workers: Dask/bench %.2fx, %.2f ms more a run (%.1f %% of a mean call)"
              % (k, warm_s / bench_s, (warm_s - bench_s) / runs * 1000 * k,
                 100 * (warm_s - bench_s) / runs * 1000 * k / mean_ms))
        extra_ms = (dask_s - bench_s) / runs * 1000 * k
        print("%d: Dask/bench %.2fx; %.2f ms more a run (%.0f %% of a mean call; fixed costs "
              "included: the workers compile each scene once, the client prepares the sweep); "
              "2 workers vs 1: %.2fx" % (k, dask_s / bench_s, extra_ms, 100 * extra_ms / mean_ms,
                                          rows[2][2] / rows[4][2]))


if __name__ == "__main__":
    sys.exit(main())
