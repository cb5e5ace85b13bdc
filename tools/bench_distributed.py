#!/usr/bin/env python3
"""Throughput of one sweep with urplan bench --threads 1 and 2 and with urplan.distributed on a
LocalCluster of 1 and 2 worker processes, in one run on this machine, and Dask's overhead per
task.

    PYTHONPATH=build/python python3 tools/bench_distributed.py [--suite mjcf/problems]
        [--planners rrt-connect] [--runs 100] [--runs-per-task 10] [--rounds 2]

Each round measures bench --threads 1 and 2, then each cluster: a first sweep (the workers import
urplan and compile each scene) and a second on the same, warm workers. A sweep's seconds are the
whole call's (reading the problems, the runs, each problem's checker costs, the files); for Dask
with its LocalCluster already started. The per-task overhead is read from Dask's task stream on
the warm sweeps: a worker's time between the end of one task and the start of the next (the
next is usually already on the worker: this is the worker's own cost a task); a run's plan
time inside a worker is compared with bench's (each table row's mean plan ms).

Prints the figures (a benchmark: nothing is asserted)."""

import argparse
import json
import logging
import os
import statistics
import subprocess
import sys
import tempfile
import time

import distributed

import urplan.distributed as ud

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def mean_plan_ms(folder):
    """The mean of the runs' plan milliseconds (the whole planning call) in folder/results.json."""
    with open(os.path.join(folder, "results.json")) as f:
        doc = json.load(f)
    return statistics.mean(r["total_ms"] for res in doc["results"] for r in res["runs_detail"])


def dask_name(workers):
    return "urplan.distributed, %d worker%s" % (workers, "s" * (workers > 1))


def dask_sweep(client, out, args, planners):
    """One distributed sweep: (seconds, task stream)."""
    with distributed.get_task_stream(client) as stream:
        t0 = time.monotonic()
        ud.bench(out=out, suites=[args.suite], planners=planners, runs=args.runs,
                 time_limit=900, no_plots=True, client=client, runs_per_task=args.runs_per_task)
        seconds = time.monotonic() - t0
    return seconds, stream.data


def idle_ms(stream):
    """Per task: a worker's milliseconds between the end of one task and the start of the next
    (the result sent, the next task, usually already there, started)."""
    compute = {}
    for task in stream:
        for ss in task["startstops"]:
            if ss["action"] == "compute":
                compute.setdefault(task["worker"], []).append((ss["start"], ss["stop"]))
    idle, gaps = 0.0, 0
    for spans in compute.values():
        spans.sort()
        idle += sum(spans[i + 1][0] - spans[i][1] for i in range(len(spans) - 1))
        gaps += len(spans) - 1
    return 1000 * idle / max(gaps, 1)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--suite", default=os.path.join(SOURCE, "mjcf", "problems"))
    parser.add_argument("--planners", default="rrt-connect")
    parser.add_argument("--runs", type=int, default=100)
    parser.add_argument("--runs-per-task", type=int, default=10)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--urplan", default=os.path.join(SOURCE, "build", "urplan"))
    args = parser.parse_args()
    planners = args.planners.split(",")
    # bench runs in this environment, without what a LocalCluster's nanny puts in it
    # (MALLOC_TRIM_THRESHOLD_: it is inherited by the processes started after it).
    env = dict(os.environ)
    walls = {}  # name -> [seconds of each round]
    plans = {}  # name -> [mean plan ms of each round]
    over = {1: [], 2: []}
    runs = 0
    with tempfile.TemporaryDirectory() as tmp:
        for round_ in range(args.rounds):
            for threads in (1, 2):
                out = os.path.join(tmp, "bench%d-%d" % (threads, round_))
                t0 = time.monotonic()
                proc = subprocess.run(
                    [args.urplan, "bench", "--suite", args.suite, "--planners", args.planners,
                     "--runs", str(args.runs), "--threads", str(threads), "--time-limit", "900",
                     "--no-plots", "--out", out], capture_output=True, text=True, check=True,
                    env=env)
                name = "urplan bench --threads %d" % threads
                walls.setdefault(name, []).append(time.monotonic() - t0)
                runs = json.loads(proc.stdout)["runs"]
                plans.setdefault(name, []).append(mean_plan_ms(out))
            for workers in (1, 2):
                with distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                              processes=True, host="127.0.0.1",
                                              dashboard_address=None,
                                              silence_logs=logging.ERROR) as cluster, \
                        distributed.Client(cluster) as client:
                    for warm in (False, True):
                        out = os.path.join(tmp, "dask%d-%d-%d" % (workers, round_, warm))
                        seconds, stream = dask_sweep(client, out, args, planners)
                        key = dask_name(workers) + (", warm" if warm else ", first")
                        walls.setdefault(key, []).append(seconds)
                        plans.setdefault(key, []).append(mean_plan_ms(out))
                        if warm:
                            over[workers].append(idle_ms(stream))
    mean_plan = statistics.mean(plans["urplan bench --threads 1"])
    print("sweep: %s, planners %s, %d runs each (%d runs), %d a Dask task, %d rounds; mean plan "
          "%.2f ms (bench --threads 1)" % (os.path.relpath(args.suite, SOURCE), args.planners,
                                           args.runs, runs, args.runs_per_task, args.rounds,
                                           mean_plan))
    print("%-38s %s %10s %14s" % ("", " ".join("%9s" % ("round %d s" % (r + 1))
                                                for r in range(args.rounds)),
                                  "runs/s", "mean plan ms"))
    for name, seconds in walls.items():
        print("%-38s %s %10.1f %14.2f" % (name, " ".join("%9.2f" % s for s in seconds),
                                          runs / statistics.mean(seconds),
                                          statistics.mean(plans[name])))
    w = {k: statistics.mean(v) for k, v in walls.items()}
    for k in (1, 2):
        bench_s = w["urplan bench --threads %d" % k]
        dask_s = w[dask_name(k) + ", warm"]
        print("%d: warm workers / bench --threads %d: %.3fx, %+.2f ms a run (%+.1f %% of a mean "
              "plan)" % (k, k, dask_s / bench_s, (dask_s - bench_s) / runs * 1000 * k,
                         100 * (dask_s - bench_s) / runs * 1000 * k / mean_plan))
        idle = statistics.mean(over[k])
        print("%d: Dask's overhead per task (a worker's time between tasks): %.2f ms, %.2f %% of "
              "a task's %d plans, %.1f %% of one plan" % (k, idle, 100 * idle / (
                  args.runs_per_task * mean_plan), args.runs_per_task, 100 * idle / mean_plan))
    print("2 workers vs 1 (warm): %.2fx; bench --threads 2 vs 1: %.2fx"
          % (w[dask_name(1) + ", warm"] / w[dask_name(2) + ", warm"],
             w["urplan bench --threads 1"] / w["urplan bench --threads 2"]))


if __name__ == "__main__":
    sys.exit(main())
