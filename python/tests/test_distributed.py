"""urplan.distributed on Dask LocalClusters of worker processes on loopback: a sweep's results
equal `urplan bench`'s apart from wall times; a worker killed mid-sweep loses nothing; a run that
raises is that run's failure; a scheduler that goes away is an error with the finished runs
written; Ctrl-C keeps what finished; a dataset is the same on one worker or two."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import urplan

distributed = pytest.importorskip("distributed", reason="python3-distributed is not installed")
import dask  # noqa: E402  (with distributed)

import urplan.distributed as ud  # noqa: E402

from conftest import SOURCE_DIR, run_cli  # noqa: E402

PROBLEMS = [str(SOURCE_DIR / "mjcf" / "problems" / "seed.json"),
            str(SOURCE_DIR / "mjcf" / "problems" / "cluttered.json")]


def normalized(doc):
    """results.json without what the clock gives: seconds, threads, the checker's costs and
    every time (*_ms, ms, *_us)."""
    if isinstance(doc, dict):
        return {k: normalized(v) for k, v in doc.items()
                if k not in ("seconds", "threads", "checker") and k != "ms"
                and not k.endswith("_ms") and not k.endswith("_us")}
    if isinstance(doc, list):
        return [normalized(v) for v in doc]
    return doc


def results(folder):
    with open(os.path.join(folder, "results.json")) as f:
        return json.load(f)


def bench_cli(tmp_path, name, *args):
    out = str(tmp_path / name)
    status, _, err = run_cli("bench", *args, "--time-limit", "900", "--no-plots", "--out", out)
    assert status == 0, err
    return results(out)


def test_a_suite_sweep_on_two_workers_writes_what_urplan_bench_writes(tmp_path):
    suite = str(SOURCE_DIR / "mjcf" / "problems")  # eight problems, generated/ included
    single = bench_cli(tmp_path, "single", "--suite", suite, "--planners", "rrt-connect",
                       "--runs", "2")
    out = tmp_path / "dask"
    done = []
    summary = ud.bench(out=out, suites=[suite], planners=["rrt-connect"], runs=2,
                       time_limit=900, no_plots=True, workers=2,
                       progress=lambda d, t: done.append((d, t)))
    assert summary["runs"] == 16 and summary["problems"] == 8 and not summary["interrupted"]
    # Each problem's two runs are one task (runs_per_task=10).
    assert [d for d, _ in done] == list(range(2, 17, 2)) and done[-1] == (16, 16)
    assert normalized(results(out)) == normalized(single)
    assert results(out)["runs_finished"] == 16
    assert (out / "report.md").read_text().startswith("# ")
    assert len(os.listdir(out / "ompl")) == 8
    # And two planners on two problems, pf's runs as deterministic as RRT-Connect's.
    args = []
    for p in PROBLEMS:
        args += ["--problem", p]
    single = bench_cli(tmp_path, "two", *args, "--planners", "rrt-connect,pf", "--runs", "2")
    ud.bench(out=tmp_path / "dask2", problems=PROBLEMS, planners=["rrt-connect", "pf"], runs=2,
             time_limit=900, no_plots=True, workers=2)
    assert normalized(results(tmp_path / "dask2")) == normalized(single)


def test_the_malloc_tuning_applies_with_dasks_trim_threshold_and_only_there():
    code = "import urplan._urplan as u; print(u._worker_malloc(), u._worker_malloc())"
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    for extra, expected in (({}, "False"),
                            ({"MALLOC_TRIM_THRESHOLD_": "65536"}, "True"),
                            ({"MALLOC_TRIM_THRESHOLD_": "131072"}, "False"),
                            ({"MALLOC_TRIM_THRESHOLD_": "65536",
                              "MALLOC_MMAP_THRESHOLD_": "262144"}, "False")):
        run = subprocess.run([sys.executable, "-c", code], env={**env, **extra},
                             capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        assert run.stdout.split() == [expected, expected], extra


def test_a_worker_killed_mid_sweep_loses_nothing_and_counts_nothing_twice(tmp_path):
    single = bench_cli(tmp_path, "single", "--problem", PROBLEMS[1], "--planners", "pf",
                       "--runs", "16")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None,
                                  silence_logs=50) as cluster, \
            distributed.Client(cluster) as client:
        pids = client.run(os.getpid)
        # Dask starts its workers with MALLOC_TRIM_THRESHOLD_ set: the tasks' malloc tuning
        # applies there.
        import distributed_helpers
        assert set(client.run(distributed_helpers.worker_malloc).values()) == {True}
        victim = sorted(pids.values())[0]
        killed = []

        def progress(done, total):
            if not killed:
                os.kill(victim, signal.SIGKILL)  # its running and queued runs are lost
                killed.append(done)

        summary = ud.bench(out=tmp_path / "dask", problems=[PROBLEMS[1]], planners=["pf"],
                           runs=16, time_limit=900, no_plots=True, client=client,
                           progress=progress, runs_per_task=1)
    assert killed == [1]
    assert summary["runs"] == 16 and not summary["interrupted"]
    doc = results(tmp_path / "dask")
    assert doc["runs_finished"] == 16
    assert [r["seed"] for r in doc["results"][0]["runs_detail"]] == list(range(1, 17))
    assert normalized(doc) == normalized(single)


def test_a_run_that_raises_is_that_runs_failure_and_the_sweep_goes_on(tmp_path):
    import distributed_helpers
    summary = ud.bench(out=tmp_path / "dask", problems=[PROBLEMS[0]], planners=["rrt-connect"],
                       runs=3, time_limit=900, no_plots=True, workers=1,
                       _task=distributed_helpers.raise_on_seed_2)
    assert summary["runs"] == 3 and summary["invalid_problems"] == 1
    runs = results(tmp_path / "dask")["results"][0]["runs_detail"]
    assert [r["status"] for r in runs] == ["solved", "unreadable", "solved"]
    report = (tmp_path / "dask" / "report.md").read_text()
    assert "the run raised on its worker: RuntimeError: seed 2 fails here" in report


def test_a_scheduler_that_goes_away_is_an_error_and_the_finished_runs_are_kept(tmp_path):
    import distributed_helpers
    file = tmp_path / "scheduler.json"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    scheduler = subprocess.Popen(
        [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port",
         "0", "--no-dashboard", "--scheduler-file", str(file)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    worker = None
    try:
        for _ in range(6000):  # waits for the file (a safety net, not a verdict)
            if file.exists() and file.stat().st_size > 0:
                break
            time.sleep(0.01)
        address = json.loads(file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        worker = subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
             "--no-dashboard", "--no-nanny"], stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL, env=env)

        def progress(done, total):
            if done == 1:
                scheduler.kill()

        with dask.config.set({"distributed.comm.timeouts.connect": "3s"}):
            with pytest.raises(urplan.Error, match="the scheduler went away") as raised:
                ud.bench(out=tmp_path / "dask", problems=[PROBLEMS[0]], planners=["rrt-connect"],
                         runs=10, time_limit=900, no_plots=True, scheduler=address,
                         progress=progress, runs_per_task=1,
                         _task=distributed_helpers.wait_then_run)
        assert "of 10 runs finished" in str(raised.value)
        doc = results(tmp_path / "dask")
        assert doc["interrupted"] is True
        assert 1 <= doc["runs_finished"] < 10
        assert "**Interrupted** (the scheduler went away)" in (
            tmp_path / "dask" / "report.md").read_text()
    finally:
        scheduler.kill()
        if worker is not None:
            worker.kill()
            worker.wait()
        scheduler.wait()


def test_the_command_keeps_what_finished_on_ctrl_c_and_refuses_bad_input(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    out = tmp_path / "cli"
    proc = subprocess.Popen(
        [sys.executable, "-m", "urplan.distributed", "bench", "--problem", PROBLEMS[1],
         "--planners", "pf", "--runs", "2000", "--time-limit", "900", "--no-plots",
         "--workers", "1", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    line = proc.stderr.readline()  # the first "done/total runs" line (blocks until it comes)
    while line and "runs" not in line:
        line = proc.stderr.readline()
    assert "/2000 runs" in line
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    doc = results(out)
    assert doc["interrupted"] is True and 1 <= doc["runs_finished"] < 2000
    # Bad input: exit 2 naming it, nothing written.
    bad = subprocess.run(
        [sys.executable, "-m", "urplan.distributed", "bench", "--problem",
         str(tmp_path / "none.json"), "--workers", "1", "--out", str(tmp_path / "bad")],
        capture_output=True, text=True, env=env, timeout=600)
    assert bad.returncode == 2
    assert "none.json" in bad.stderr
    assert not (tmp_path / "bad").exists()


def test_urplan_bench_with_workers_runs_the_same_sweep_on_dask(tmp_path):
    single = bench_cli(tmp_path, "single", "--problem", PROBLEMS[0], "--planners", "rrt-connect",
                       "--runs", "3")
    status, out, err = run_cli("bench", "--problem", PROBLEMS[0], "--planners", "rrt-connect",
                               "--runs", "3", "--time-limit", "900", "--no-plots", "--workers",
                               "2", "--out", str(tmp_path / "dask"))
    assert status == 0, err
    assert json.loads(out)["runs"] == 3
    assert normalized(results(tmp_path / "dask")) == normalized(single)
    # What a sweep on Dask does not take is refused before any work.
    status, _, err = run_cli("bench", "--problem", PROBLEMS[0], "--threads", "2", "--workers",
                             "2", "--out", str(tmp_path / "no"), check=False)
    assert status == 2 and "--threads is for one machine" in err
    assert not (tmp_path / "no").exists()


def test_a_dataset_is_the_same_on_one_worker_or_two_and_its_paths_are_free(tmp_path):
    # The arm alone: every problem solves.
    scene = urplan.Scene(str(SOURCE_DIR / "mjcf" / "ur5.xml"))
    one = ud.plan_dataset(scene, 6, out=tmp_path / "one", shard_size=4, seed=3, workers=1)
    two = ud.plan_dataset(scene, 6, out=tmp_path / "two", shard_size=4, seed=3, workers=2)
    assert [s["file"] for s in one["shards"]] == ["shard_00000.npz", "shard_00001.npz"]
    assert [s["count"] for s in one["shards"]] == [4, 2]
    assert one["solved"] == two["solved"] == 6
    for shard in one["shards"]:
        a = np.load(tmp_path / "one" / shard["file"])
        b = np.load(tmp_path / "two" / shard["file"])
        for name in a.files:
            assert np.array_equal(a[name], b[name]), name
        for i in range(len(a["index"])):
            if not a["solved"][i]:
                continue
            path = a["waypoints"][a["offsets"][i]:a["offsets"][i + 1]]
            assert np.allclose(path[0], a["start"][i]) and np.allclose(path[-1], a["goal"][i])
            # Every waypoint and 50 points on every segment are free.
            dense = np.concatenate([p + np.linspace(0, 1, 50)[:, None] * (q - p)
                                    for p, q in zip(path[:-1], path[1:])])
            assert scene.check(dense)["valid"].all()
    assert json.loads((tmp_path / "one" / "dataset.json").read_text())["n"] == 6
