"""Tasks for test_distributed.py's worker processes (a module of its own, so that the workers
import it by name): one that raises for one seed, one that waits before it runs."""

import time

import urplan.distributed


def raise_on_seed_2(problem, planner, seed, time_limit, cpu_time_limit):
    if seed == 2:
        raise RuntimeError("seed 2 fails here")
    return urplan.distributed._bench_task(problem, planner, seed, time_limit, cpu_time_limit)


def wait_then_run(problem, planner, seed, time_limit, cpu_time_limit):
    # Keeps the sweep going while the test stops its scheduler (the verdict is what was written,
    # not how long anything took).
    time.sleep(0.5)
    return urplan.distributed._bench_task(problem, planner, seed, time_limit, cpu_time_limit)


def worker_malloc():
    """urplan._urplan._worker_malloc() on a worker."""
    import urplan._urplan
    return urplan._urplan._worker_malloc()
