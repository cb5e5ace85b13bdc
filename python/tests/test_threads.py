"""Planning releases the GIL: threads plan side by side, with the results of one after the other."""

import threading

import numpy as np

import urplan
from conftest import SOURCE_DIR

PROBLEMS = [SOURCE_DIR / "mjcf" / "problems" / "seed.json",
            SOURCE_DIR / "mjcf" / "problems" / "seed_moved.json"]


def test_two_threads_two_scenes_same_results():
    problems = [urplan.load_problem(p) for p in PROBLEMS]
    seeds = [1, 2, 3]

    def plan_all(p):
        return [urplan.plan(p.scene, p.start, p.goal, seed=s, time_limit=900.0) for s in seeds]

    sequential = [plan_all(p) for p in problems]
    threaded = [None, None]

    def worker(i):
        threaded[i] = plan_all(problems[i])

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for one, other in zip(sequential, threaded):
        for a, b in zip(one, other):
            assert a.status == b.status == "solved"
            np.testing.assert_array_equal(a.positions, b.positions)
            assert a.stats == b.stats


def test_python_runs_while_planning(problem):
    # The report's RRT without goal bias does not finish the seed problem in 0.3 s: the call
    # runs to its time limit, while the other thread counts as long as the GIL is free.
    count = 0
    stop = threading.Event()

    def counter():
        nonlocal count
        while not stop.is_set():
            count += 1

    t = threading.Thread(target=counter)
    t.start()
    try:
        before = count
        # A fixed budget of iterations (not a time limit): the verdict is whether the other thread
        # ran at all while the search did, which a held GIL forbids.
        urplan.plan(problem.scene, problem.start, problem.goal, planner="rrt", goal_bias=0.0,
                    max_iterations=1000, time_limit=900.0)
        during = count - before
    finally:
        stop.set()
        t.join()
    assert during > 0
