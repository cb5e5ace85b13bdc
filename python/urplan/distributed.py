"""urplan's sweeps on Dask's distributed scheduler: `urplan bench` past one machine, and datasets
of certified solutions.

    from distributed import Client
    import urplan.distributed
    urplan.distributed.bench(suites=["mjcf/problems"], planners=["rrt-connect"], runs=20,
                             client=Client("tcp://HOST:8786"), out="bench/")

or from a shell, `python3 -m urplan.distributed bench --suite mjcf/problems --scheduler
tcp://HOST:8786 --out bench/` (`--workers N` starts a LocalCluster of N processes here instead).

A Dask task runs up to runs_per_task seeds (default 10) of one problem and planner and is keyed
by them and the limits: a run's seed is its number, 1..runs, as `urplan bench` gives it, never
the worker's or the order's, so the same sweep
gives the same results anywhere; a worker that dies has its tasks rerun elsewhere by the
scheduler, and a result is kept once per key. The records come back to this process, which
writes results.json, report.md, ompl/*.log and plots/ with `urplan bench`'s own writer (the C++
WriteSuite): the same files as `urplan bench` on the same sweep, apart from wall times.

Workers read the problem and scene files by path (each worker compiles a scene once and keeps
it): every worker must see the files at the same paths, e.g. on a shared file system, as Dask's
file-based tools assume.

On a worker started with Dask's MALLOC_TRIM_THRESHOLD_=65536 (its nanny sets it) and no
MALLOC_MMAP_THRESHOLD_, the first task raises glibc's mmap and trim thresholds to where its dynamic
ones can rise (32 MiB and 64 MiB): with the setting alone every plan's large blocks are mmapped
afresh, 12 % of a plan's time (docs/PITFALLS.md).
"""

from __future__ import annotations

import argparse
import hashlib
import importlib
import json
import os
import signal as _signal
import sys
import tempfile
import time
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union

# The compiled module, and Dask's (untyped) distributed, as Any for the type checker.
_urplan: Any = importlib.import_module("urplan._urplan")


def _distributed() -> Any:
    return importlib.import_module("distributed")

PathLike = Union[str, "os.PathLike[str]"]
Progress = Optional[Callable[[int, int], None]]
Task = Callable[[str, str, int, Optional[float], float], str]

__all__ = ["bench", "plan_dataset", "main"]

# ---- runs on the workers -------------------------------------------------------------------------


def _failed_record(problem: str, planner: str, seed: int, message: str) -> str:
    """The record of a run that raised: counted invalid with the reason, as bench counts a
    problem it cannot pose; the sweep goes on."""
    # A message from an exception may hold what UTF-8 cannot (a lone surrogate of a file name).
    text = message.encode("utf-8", "backslashreplace").decode("utf-8")
    record: str = _urplan._failed_record(problem, planner, seed, text)
    return record


def _bench_task(problem: str, planner: str, seed: int, time_limit: Optional[float],
                cpu_time_limit: float) -> str:
    """One run, as `urplan bench` makes it (urplan._urplan._bench_run), on a worker."""
    result: str = _urplan._bench_run(problem, planner, seed, time_limit, cpu_time_limit)
    return result


def _guarded(task: Task, problem: str, planner: str, seed: int, time_limit: Optional[float],
             cpu_time_limit: float) -> str:
    """A task whose exception becomes that run's failure, recorded, instead of the sweep's."""
    try:
        return task(problem, planner, seed, time_limit, cpu_time_limit)
    except Exception as error:  # noqa: BLE001 (any error of one run is that run's)
        return _failed_record(problem, planner, seed, "the run raised on its worker: %s: %s"
                              % (type(error).__name__, error))


def _runs(task: Task, problem: str, planner: str, seeds: List[int], time_limit: Optional[float],
          cpu_time_limit: float) -> List[str]:
    """One Dask task: the runs of one problem and planner with these seeds, each guarded."""
    _urplan._worker_malloc()
    return [_guarded(task, problem, planner, seed, time_limit, cpu_time_limit) for seed in seeds]


# ---- the client side ---------------------------------------------------------------------------


def _key(*parts: object) -> str:
    """A task's key from what it computes (the same key is one task, wherever it runs)."""
    digest = hashlib.sha256("\0".join(map(str, parts)).encode()).hexdigest()[:24]
    return "urplan-" + digest


def _client(client: Any, scheduler: Optional[str], workers: Optional[int]) -> Tuple[Any, Any]:
    """The client to use and the cluster this call started (None when it was given one)."""
    distributed = _distributed()
    if client is not None:
        if scheduler is not None or workers is not None:
            raise _urplan.InputError("client: give a client, a scheduler address or a worker "
                                     "count, not more than one")
        return client, None
    if scheduler is not None and workers is not None:
        raise _urplan.InputError("scheduler: give a scheduler address or a worker count, not both")
    if scheduler is not None:
        try:
            # Connecting, and reconnecting after a lost connection, take Dask's
            # distributed.comm.timeouts.connect (30 s unless configured).
            return distributed.Client(scheduler), None
        except (OSError, TimeoutError) as error:
            raise _urplan.Error("scheduler %s: cannot connect: %s" % (scheduler, error)) from None
    n = workers if workers is not None else (os.cpu_count() or 1)
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise _urplan.InputError("workers: a number of worker processes, 1 or more")
    import logging
    cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                       host="127.0.0.1", dashboard_address=None,
                                       silence_logs=logging.ERROR)
    return distributed.Client(cluster), cluster


Chunk = Tuple[str, str, List[int]]  # a task's problem, planner and seeds


def _gather(client: Any, futures: Dict[Any, Chunk], total: int,
            progress: Progress) -> Tuple[Dict[str, List[str]], int, str, Optional[BaseException]]:
    """The results of the futures as they finish: ({key: records}, signal, stop_reason, error)."""
    import concurrent.futures
    distributed = _distributed()
    results: Dict[str, List[str]] = {}
    done = 0
    signal, reason, error = 0, "", None
    try:
        for future in distributed.as_completed(list(futures)):
            try:
                results[future.key] = future.result()
            except Exception as failure:  # noqa: BLE001 (a task that could not be computed)
                # Cancelled (the client closed: its scheduler went away) or a lost connection
                # stop the sweep; anything else is that run's failure.
                if (isinstance(failure, (OSError, TimeoutError, concurrent.futures.CancelledError))
                        or future.status == "cancelled"):
                    raise
                problem, planner, seeds = futures[future]
                results[future.key] = [_failed_record(
                    problem, planner, seed, "the run failed on the cluster: %s: %s"
                    % (type(failure).__name__, failure)) for seed in seeds]
            done += len(results[future.key])
            if progress is not None:
                progress(done, total)
    except KeyboardInterrupt:
        signal = _signal.SIGINT
    except Exception as failure:  # noqa: BLE001 (the scheduler or the connection went away)
        reason, error = "the scheduler went away", failure
    if signal or reason:
        try:
            client.cancel([f for f in futures if f.key not in results])
        except Exception:  # noqa: BLE001 (a client without a scheduler cannot cancel)
            pass
    return results, signal, reason, error


def bench(*, out: PathLike, suites: Iterable[PathLike] = (), problems: Iterable[PathLike] = (),
          planners: Optional[Sequence[str]] = None, runs: int = 20,
          time_limit: Optional[float] = 5.0, cpu_time_limit: float = 0.0, no_plots: bool = False,
          client: Any = None, scheduler: Optional[str] = None, workers: Optional[int] = None,
          progress: Progress = None, runs_per_task: int = 10,
          _task: Optional[Task] = None) -> Dict[str, Any]:
    """bench(*, out, suites=(), problems=(), planners=None, runs=20, time_limit=5.0,
    cpu_time_limit=0.0, no_plots=False, client=None, scheduler=None, workers=None,
    progress=None, runs_per_task=10) -> dict: `urplan bench` on Dask: every planner on every
    problem of the suite folders and problem files over seeds 1..runs, a Dask task per
    runs_per_task seeds of one problem and planner (keyed by them), on `client` (a
    distributed.Client), on the scheduler at `scheduler` ("tcp://HOST:PORT"), or on a
    LocalCluster of `workers` processes started here (default: one per CPU). Writes out/
    results.json, report.md, ompl/*.log and plots/ as `urplan bench` writes them and returns
    bench's summary. progress(done, total) is called as runs finish. Ctrl-C cancels the runs
    left and writes what finished (interrupted: True; KeyboardInterrupt is raised after).
    A run that raises is recorded as that run's failure; a scheduler that goes away raises
    urplan.Error after the finished runs are written. Bad options raise urplan.InputError
    before any task."""
    options: Dict[str, Any] = {"suites": [os.fspath(s) for s in suites],
               "problems": [os.fspath(p) for p in problems],
               "planners": list(planners or []), "runs": runs,
               "time_limit": time_limit, "cpu_time_limit": cpu_time_limit,
               "out": os.fspath(out), "no_plots": bool(no_plots), "threads": 1}
    if not isinstance(runs_per_task, int) or isinstance(runs_per_task, bool) or runs_per_task < 1:
        raise _urplan.InputError("runs_per_task: runs in one Dask task, 1 or more")
    sweep = _urplan._BenchSweep(json.dumps(options))
    task = _task or _bench_task
    client, cluster = _client(client, scheduler, workers)
    try:
        started, t0 = _urplan._utc_now(), time.monotonic()
        # The runs of each problem and planner in tasks of runs_per_task seeds (a task costs
        # Dask about a millisecond: more runs a task, less of it per run).
        chunks: List[Chunk] = []
        for problem, planner, seed in sweep.jobs():
            if (chunks and chunks[-1][0] == problem and chunks[-1][1] == planner
                    and len(chunks[-1][2]) < runs_per_task):
                chunks[-1][2].append(seed)
            else:
                chunks.append((problem, planner, [seed]))
        # One call for every task (client.map sends them to the scheduler together).
        keys = [_key("bench", p, planner, seeds, time_limit, cpu_time_limit)
                for p, planner, seeds in chunks]
        n = len(chunks)
        submitted = client.map(_runs, [task] * n, [c[0] for c in chunks], [c[1] for c in chunks],
                               [c[2] for c in chunks], [time_limit] * n, [cpu_time_limit] * n,
                               key=keys, pure=False)
        futures = dict(zip(submitted, chunks))
        results, signal, reason, error = _gather(client, futures, sweep.total, progress)
        # In the sweep's order (the writer orders them too).
        records = [r for f in futures if f.key in results for r in results[f.key]]
        doc = json.loads(sweep.write(records, signal, time.monotonic() - t0, started, reason))
    finally:
        if cluster is not None:
            client.close()
            cluster.close()
    for note in doc["notes"]:
        print("urplan.distributed: " + note, file=sys.stderr)
    summary: Dict[str, Any] = doc["summary"]
    if signal:
        raise KeyboardInterrupt
    if reason:
        raise _urplan.Error("%s (%s: %s): %d of %d runs finished; %s holds them"
                            % (reason, type(error).__name__, error, len(records), sweep.total,
                               os.path.join(options["out"], "results.json")))
    return summary


# ---- datasets ------------------------------------------------------------------------------------


def _problem_seed(seed: int, index: int) -> int:
    """Problem `index`'s seed: from the dataset's seed and the index alone (numpy's SeedSequence
    of the pair), below 2**62."""
    import numpy as np
    state = np.random.SeedSequence([seed, index]).generate_state(1, dtype=np.uint64)[0]
    return int(state) >> 2


Row = Tuple[int, int, Any, Any, str, Any]


def _dataset_shard(scene: Any, planner: str, seed: int, first: int, count: int,
                   time_limit: float, padding: float) -> List[Row]:
    """Problems first..first+count-1: a random valid start and goal each (from its own seed),
    planned with that seed; the solved ones are certified paths."""
    import numpy as np
    import urplan
    _urplan._worker_malloc()
    lower, upper = np.asarray(scene.lower), np.asarray(scene.upper)
    rows: List[Row] = []
    for index in range(first, first + count):
        problem_seed = _problem_seed(seed, index)
        rng = np.random.default_rng(problem_seed)
        ends: List[Any] = []
        while len(ends) < 2:
            q = rng.uniform(lower, upper)
            if scene.check(q, padding=padding).valid:
                ends.append(q)
        traj = urplan.plan(scene, ends[0], ends[1], planner=planner, seed=problem_seed,
                           time_limit=time_limit, padding=padding)
        path = np.asarray(traj.positions) if traj.status == "solved" else np.zeros((0, 6))
        rows.append((index, problem_seed, ends[0], ends[1], traj.status, path))
    return rows


def _write_shard(path: str, rows: List[Row]) -> None:
    """One shard as NPZ (numpy only: no Parquet library in Debian's python3 by default):
    index, problem_seed (k,); start, goal (k, 6); status (k,) str; solved (k,) bool; offsets
    (k + 1,) into waypoints (W, 6), problem i's path being waypoints[offsets[i]:offsets[i+1]]."""
    import numpy as np
    offsets = np.zeros(len(rows) + 1, dtype=np.int64)
    for i, row in enumerate(rows):
        offsets[i + 1] = offsets[i] + len(row[5])
    waypoints = np.concatenate([row[5] for row in rows]) if rows else np.zeros((0, 6))
    fd, tmp = tempfile.mkstemp(prefix=".shard-", suffix=".npz", dir=os.path.dirname(path))
    os.close(fd)
    try:
        with open(tmp, "wb") as f:
            np.savez(f, index=np.array([r[0] for r in rows], dtype=np.int64),
                     problem_seed=np.array([r[1] for r in rows], dtype=np.uint64),
                     start=np.array([r[2] for r in rows]).reshape(-1, 6),
                     goal=np.array([r[3] for r in rows]).reshape(-1, 6),
                     status=np.array([r[4] for r in rows], dtype=str),
                     solved=np.array([r[4] == "solved" for r in rows], dtype=bool),
                     offsets=offsets, waypoints=waypoints.reshape(-1, 6))
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def plan_dataset(scene: Any, n: int, *, out: PathLike, planner: str = "rrt-connect",
                 seed: int = 1, shard_size: int = 100, time_limit: float = 5.0,
                 padding: float = 0.001, client: Any = None, scheduler: Optional[str] = None,
                 workers: Optional[int] = None, progress: Progress = None) -> Dict[str, Any]:
    """plan_dataset(scene, n, *, out, planner='rrt-connect', seed=1, shard_size=100,
    time_limit=5.0, padding=0.001, client=None, scheduler=None, workers=None, progress=None)
    -> dict: n random problems on `scene` (a start and a goal drawn uniformly within the limits
    until valid at `padding`, from problem i's own seed, which depends on `seed` and i alone),
    each planned with that seed, as Dask tasks of shard_size problems. Writes out/
    shard_NNNNN.npz per task (see _write_shard; numpy's NPZ) and out/dataset.json (the
    settings, every shard's file, range and solved count); returns dataset.json's content. A
    problem's path is certified when its status is 'solved'. Ctrl-C cancels the shards left;
    those written stay, and dataset.json lists them."""
    n = int(n)
    if n < 1:
        raise _urplan.InputError("n: the number of problems, 1 or more")
    if not isinstance(shard_size, int) or shard_size < 1:
        raise _urplan.InputError("shard_size: problems per task, 1 or more")
    if planner not in _urplan.planners():
        raise _urplan.InputError("planner: unknown planner '%s'" % planner)
    folder = os.fspath(out)
    os.makedirs(folder, exist_ok=True)
    client, cluster = _client(client, scheduler, workers)
    shards: List[Dict[str, Any]] = []
    signal = 0
    t0 = time.monotonic()
    try:
        futures: Dict[Any, Tuple[int, int, int]] = {}
        for k, first in enumerate(range(0, n, shard_size)):
            count = min(shard_size, n - first)
            future = client.submit(_dataset_shard, scene, planner, seed, first, count,
                                   time_limit, padding, pure=False,
                                   key=_key("dataset", scene.path, planner, seed, first, count,
                                            time_limit, padding))
            futures[future] = (k, first, count)
        distributed = _distributed()
        try:
            for future in distributed.as_completed(list(futures)):
                k, first, count = futures[future]
                rows = future.result()
                name = "shard_%05d.npz" % k
                _write_shard(os.path.join(folder, name), rows)
                shards.append({"file": name, "first": first, "count": count,
                               "solved": sum(r[4] == "solved" for r in rows)})
                if progress is not None:
                    progress(sum(s["count"] for s in shards), n)
        except KeyboardInterrupt:
            signal = _signal.SIGINT
            client.cancel(list(futures))
    finally:
        if cluster is not None:
            client.close()
            cluster.close()
    shards.sort(key=lambda s: int(s["first"]))
    doc: Dict[str, Any] = {
           "format": "urplan-dataset", "version": 1, "scene": scene.path, "planner": planner,
           "seed": seed, "n": n, "shard_size": shard_size, "time_limit_s": time_limit,
           "padding": padding, "interrupted": bool(signal),
           "problem_seed": "numpy.random.SeedSequence([seed, index]).generate_state(1, uint64) "
                           ">> 2",
           "solved": sum(s["solved"] for s in shards), "shards": shards,
           "seconds": time.monotonic() - t0}
    with open(os.path.join(folder, "dataset.json.partial"), "w") as f:
        json.dump(doc, f, indent=2)
    os.replace(os.path.join(folder, "dataset.json.partial"), os.path.join(folder, "dataset.json"))
    if signal:
        raise KeyboardInterrupt
    return doc


# ---- the command line --------------------------------------------------------------------------


def main(argv: Optional[Sequence[str]] = None) -> int:
    """python3 -m urplan.distributed bench ...: exit 0, 2 for bad input, 1 when the scheduler
    went away (the finished runs written), 130 on Ctrl-C (the same)."""
    parser = argparse.ArgumentParser(
        prog="python3 -m urplan.distributed",
        description="urplan bench on Dask's distributed scheduler (a cluster, or local worker "
                    "processes): the same results.json, report.md, plots and OMPL logs")
    commands = parser.add_subparsers(dest="command", required=True)
    b = commands.add_parser("bench", help="every planner on every problem over seeds 1..runs")
    b.add_argument("--suite", action="append", default=[], help="folder of problem JSON files")
    b.add_argument("--problem", action="append", default=[], help="problem JSON file")
    b.add_argument("--planners", default="", help="comma-separated (default: as urplan bench)")
    b.add_argument("--runs", type=int, default=20, help="seeds 1..N per planner and problem")
    b.add_argument("--time-limit", type=float, default=None,
                   help="wall-clock seconds per run (default 5; none when only "
                        "--cpu-time-limit is given)")
    b.add_argument("--cpu-time-limit", type=float, default=0.0, help="CPU seconds per run")
    b.add_argument("--out", required=True, help="folder for results.json, report.md, ...")
    b.add_argument("--no-plots", action="store_true", help="skip the gnuplot PNGs")
    b.add_argument("--runs-per-task", type=int, default=10,
                   help="seeds of one problem and planner in one Dask task (default 10)")
    where = b.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="the Dask scheduler, tcp://HOST:PORT")
    where.add_argument("--workers", type=int, help="a LocalCluster of N worker processes here")
    args = parser.parse_args(argv)
    # The module as urplan.distributed (not __main__), so that its tasks pickle by that name.
    from urplan import distributed as module
    last = [0.0]

    def progress(done: int, total: int) -> None:
        now = time.monotonic()
        if done == total or now - last[0] >= 2.0:
            last[0] = now
            print("urplan.distributed: %d/%d runs" % (done, total), file=sys.stderr, flush=True)

    try:
        summary = module.bench(
            out=args.out, suites=args.suite, problems=args.problem,
            planners=[p for p in args.planners.split(",") if p], runs=args.runs,
            time_limit=(args.time_limit if args.time_limit is not None
                        else None if args.cpu_time_limit > 0 else 5.0),
            cpu_time_limit=args.cpu_time_limit,
            no_plots=args.no_plots, scheduler=args.scheduler, workers=args.workers,
            progress=progress, runs_per_task=args.runs_per_task)
    except _urplan.InputError as error:
        print("urplan.distributed: %s" % error, file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("urplan.distributed: interrupted; results.json and report.md hold the runs that "
              "finished", file=sys.stderr)
        return 130
    except _urplan.Error as error:
        print("urplan.distributed: %s" % error, file=sys.stderr)
        return 1
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
