"""Python-native errors and numbers: urplan's errors are ValueError, TypeError,
FileNotFoundError and ConnectionError where Python's would be; numpy scalars are numbers, bools
are not."""

import socket

import numpy as np
import pytest

import urplan
from conftest import SEED_PROBLEM


def test_the_error_classes_are_pythons():
    assert issubclass(urplan.InputError, ValueError)
    assert issubclass(urplan.InputError, urplan.Error)
    assert issubclass(urplan.ArgumentTypeError, TypeError)
    assert issubclass(urplan.ArgumentTypeError, urplan.InputError)
    assert issubclass(urplan.MissingFileError, FileNotFoundError)
    assert issubclass(urplan.MissingFileError, urplan.InputError)
    assert issubclass(urplan.ControllerError, ConnectionError)
    assert issubclass(urplan.ControllerError, urplan.Error)


def test_each_bad_input_raises_the_python_error(problem, tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        urplan.Scene(str(tmp_path / "absent.xml"))
    with pytest.raises(FileNotFoundError, match="cannot be read"):
        urplan.load_problem(str(tmp_path / "absent.json"))
    with pytest.raises(TypeError, match="seed must be an integer, got str"):
        urplan.plan(problem.scene, problem.start, problem.goal, seed="3")
    with pytest.raises(TypeError, match="must be a path"):
        urplan.Scene(3)
    with pytest.raises(ValueError, match=r"start must have shape \(6,\)"):
        urplan.plan(problem.scene, [0, 0, 0], problem.goal)
    closed = socket.socket()
    closed.bind(("127.0.0.1", 0))
    port = closed.getsockname()[1]
    closed.close()
    with pytest.raises(ConnectionError):
        urplan.arm_status("127.0.0.1", port=port, timeout=1.0)


def test_numpy_scalars_are_numbers_and_bools_are_not(problem):
    a = urplan.plan(problem.scene, problem.start, problem.goal, seed=np.int64(3),
                    max_iterations=np.int32(100000), smooth=np.bool_(True),
                    padding=np.float32(0.001))
    b = urplan.plan(problem.scene, problem.start, problem.goal, seed=3)
    assert np.array_equal(a.positions, b.positions)
    with pytest.raises(TypeError, match="seed must be an integer, got bool"):
        urplan.plan(problem.scene, problem.start, problem.goal, seed=True)
    with pytest.raises(TypeError, match="smooth must be True or False, got int"):
        urplan.plan(problem.scene, problem.start, problem.goal, smooth=0)
    with pytest.raises(TypeError, match="padding must be a number, got bool_"):
        urplan.plan(problem.scene, problem.start, problem.goal, padding=np.bool_(False))
    # Joints from any reals, numpy's included; a bool among them is refused.
    start = np.array(problem.start, dtype=np.float32).astype(np.float64)
    assert problem.scene.check(list(map(np.float64, start))).valid
    with pytest.raises(TypeError, match=r"q\[2\] is not a number \(bool\)"):
        problem.scene.check([0.0, 0.0, True, 0.0, 0.0, 0.0])


def test_a_scene_refuses_a_tcp_it_does_not_have():
    with pytest.raises(ValueError, match="no site or body named 'nope' for the TCP"):
        urplan.Scene(str(SEED_PROBLEM.parent.parent / "scenes" / "seed_workspace.xml"),
                     tcp="nope")


def test_scenes_trajectories_and_checks_pickle_and_copy(problem, tmp_path):
    import copy
    import pickle

    scene = problem.scene
    again = pickle.loads(pickle.dumps(scene))
    assert again.path == scene.path and again.tcp == scene.tcp
    assert again.joint_names == scene.joint_names
    assert np.array_equal(again.lower, scene.lower)
    assert again.check(problem.start).clearance == scene.check(problem.start).clearance
    assert copy.deepcopy(scene).path == scene.path
    # A scene loaded with options keeps them through a pickle.
    flange = urplan.Scene(scene.path, tcp="flange")
    assert pickle.loads(pickle.dumps(flange)).tcp == "flange"

    t = urplan.plan(problem.scene, problem.start, problem.goal, seed=4)
    t2 = pickle.loads(pickle.dumps(t))
    assert t2 == t and t2.status == t.status
    assert np.array_equal(t2.positions, t.positions)
    assert copy.copy(t) == t
    other = urplan.plan(problem.scene, problem.start, problem.goal, seed=5)
    assert other != t
    assert (t == "a trajectory") is False

    c = scene.check(problem.start)
    c2 = pickle.loads(pickle.dumps(c))
    assert (c2.valid, c2.clearance, c2.contacts) == (c.valid, c.clearance, c.contacts)
    assert np.array_equal(c2.q, c.q)


def _plan_in_a_worker(args):
    scene, start, goal, seed = args
    return urplan.plan(scene, start, goal, seed=seed)


def test_multiprocessing_takes_scenes_and_returns_trajectories(problem):
    import multiprocessing

    jobs = [(problem.scene, problem.start, problem.goal, seed) for seed in (1, 2)]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        results = pool.map(_plan_in_a_worker, jobs)
    for (_, _, _, seed), r in zip(jobs, results):
        assert r == urplan.plan(problem.scene, problem.start, problem.goal, seed=seed)


def test_batches_of_configurations(problem):
    scene = problem.scene
    rng = np.random.default_rng(3)
    qs = rng.uniform(scene.lower, scene.upper, size=(200, 6))
    batch = scene.check(qs)
    assert batch["valid"].shape == (200,) and batch["valid"].dtype == bool
    for i in range(0, 200, 37):  # each row as one by one
        one = scene.check(qs[i])
        assert batch["valid"][i] == one.valid
        assert batch["clearance"][i] == one.clearance
        assert batch["within_limits"][i] == one.within_limits
    assert 0 < batch["valid"].sum() < 200
    pos, quat = scene.fk(qs)
    assert pos.shape == (200, 3) and quat.shape == (200, 4)
    poses = scene.pose(qs)
    assert poses.shape == (200, 6)
    for i in (0, 99, 199):
        p1, q1 = scene.fk(qs[i])
        assert np.array_equal(pos[i], p1) and np.array_equal(quat[i], q1)
        assert np.array_equal(poses[i], scene.pose(qs[i]))
    bad = qs.copy()
    bad[5, 2] = np.nan
    with pytest.raises(ValueError, match=r"q\[5, 2\] is not a finite number"):
        scene.check(bad)
    with pytest.raises(ValueError, match=r"q must have shape \(N, 6\), got \(3, 5\)"):
        scene.check(np.zeros((3, 5)))


def test_plan_many_equals_plan_one_by_one(problem):
    starts = np.array([problem.start] * 3)
    goals = np.array([problem.goal] * 3)
    goals[1, 0] += 0.1
    for threads in (1, 2):
        many = urplan.plan_many(problem.scene, starts, goals, seed=5, threads=threads)
        assert len(many) == 3
        for i, t in enumerate(many):  # row i plans with seed + i
            assert t == urplan.plan(problem.scene, starts[i], goals[i], seed=5 + i)
    # Seeds given per row; the same seed for identical rows gives identical paths.
    same = urplan.plan_many(problem.scene, starts[[0, 0]], goals[[0, 0]], seeds=[9, 9])
    assert same[0] == same[1] == urplan.plan(problem.scene, starts[0], goals[0], seed=9)
    with pytest.raises(ValueError, match="seeds must have one seed per row: 1 for 3 rows"):
        urplan.plan_many(problem.scene, starts, goals, seeds=[1])
    # A bad row is that row's status; the others keep their results.
    bad = goals.copy()
    bad[2, 2] = 3.5  # the elbow beyond its limit
    rows = urplan.plan_many(problem.scene, starts, bad, seed=5, threads=2)
    assert [t.status for t in rows] == ["solved", "solved", "invalid_goal"]
    assert "goals[2]: elbow_joint = 3.5 is outside" in rows[2].message
    assert rows[0] == urplan.plan(problem.scene, starts[0], goals[0], seed=5)
    collide = np.array(problem.start)
    collide[1] = -0.2  # the shoulder lifted into the table
    if not problem.scene.check(collide).valid:
        rows = urplan.plan_many(problem.scene, [collide], [problem.goal])
        assert rows[0].status == "invalid_start" and rows[0].message
    with pytest.raises(ValueError, match="starts and goals must have as many rows"):
        urplan.plan_many(problem.scene, starts, goals[:2])
    with pytest.raises(TypeError, match="progress must be a callable"):
        urplan.plan_many(problem.scene, starts, goals, progress=3)


def test_plan_many_reports_progress_and_keeps_what_finished_on_ctrl_c(problem):
    starts = np.array([problem.start] * 6)
    goals = np.array([problem.goal] * 6)
    calls = []
    rows = urplan.plan_many(problem.scene, starts, goals, threads=2,
                            progress=lambda done, total: calls.append((done, total)))
    assert all(t.status == "solved" for t in rows)
    assert calls[-1] == (6, 6) and all(total == 6 for _, total in calls)
    assert [done for done, _ in calls] == sorted(done for done, _ in calls)
    # Ctrl-C (here raised by the progress callback at its first call, as a SIGINT would arrive
    # there): the plans stop, no row starts, what finished is kept.
    n = 3000
    raised = []

    def interrupt(done, total):
        raised.append(done)
        raise KeyboardInterrupt

    import warnings
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rows = urplan.plan_many(problem.scene, np.array([problem.start] * n),
                                np.array([problem.goal] * n), threads=1, progress=interrupt)
    assert len(rows) == n
    assert {t.status for t in rows} <= {"solved", "interrupted"}
    if raised:  # the batch outlasted the first poll (0.1 s; on this machine always)
        assert sum(t.status == "interrupted" for t in rows) >= 1
        assert any("interrupted (Ctrl-C)" in str(w.message) for w in caught)
        for i, t in enumerate(rows[:3]):
            if t.status == "solved":
                assert t == urplan.plan(problem.scene, problem.start, problem.goal, seed=1 + i)


def test_the_example_models_ship_with_the_package(tmp_path):
    files = urplan.data.files()
    assert "scenes/seed_workspace.xml" in files and "problems/seed.json" in files
    assert "tasks/pick_place.json" in files and "ur5/ur5_arm.xml" in files
    seed = urplan.data.path("seed.json")
    assert seed == urplan.data.path("problems/seed.json")
    problem = urplan.load_problem(seed)  # its scene by its relative path, beside it
    assert problem.scene.check(problem.start).valid
    assert urplan.Scene(urplan.data.path("seed_workspace.xml")).joint_names == \
        problem.scene.joint_names
    with pytest.raises(FileNotFoundError, match="urplan.data has no file 'absent.xml'"):
        urplan.data.path("absent.xml")
    with pytest.raises(TypeError):
        urplan.data.path(3)  # type: ignore[arg-type]
