"""plan(): the command line's path and stats for the same seed, options, failures."""

import json
import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import urplan
from conftest import SEED_PROBLEM, cli_error, run_cli


def test_solved_trajectory(solved, problem):
    assert solved.status == "solved" and solved.message == ""
    p = solved.positions
    assert p.dtype == np.float64 and p.ndim == 2 and p.shape[1] == 6 and len(solved) == len(p)
    np.testing.assert_array_equal(p[0], problem.start)
    np.testing.assert_array_equal(p[-1], problem.goal)
    t = solved.time_from_start
    assert t.shape == (len(p),) and t[0] == 0 and np.all(np.diff(t) > 0)
    assert solved.duration == t[-1]
    assert solved.stats["status"] == "solved"
    assert solved.stats["waypoints"] == len(p)
    assert solved.stats["min_clearance"] > 0
    assert 0 < solved.total_ms and solved.plan_ms <= solved.total_ms
    assert solved.scene is problem.scene


def test_same_as_cli(tmp_path, solved):
    out = tmp_path / "t.json"
    status, _, _ = run_cli("plan", "--problem", SEED_PROBLEM, "--seed", 1, "--out", out)
    assert status == 0
    doc = json.loads(out.read_text())
    assert solved.stats == doc["stats"]
    assert solved.positions.tolist() == [pt["positions"] for pt in doc["points"]]
    assert solved.time_from_start.tolist() == [pt["time_from_start"] for pt in doc["points"]]
    assert solved.raw_path.tolist() == doc["raw_path"]


def test_same_seed_same_path(problem, solved):
    again = urplan.plan(problem.scene, problem.start.tolist(), tuple(problem.goal), seed=1)
    np.testing.assert_array_equal(again.positions, solved.positions)
    other = urplan.plan(problem.scene, problem.start, problem.goal, seed=2)
    assert other.status == "solved"


def test_planner_options_as_cli_flags(tmp_path, problem):
    raw = urplan.plan(problem.scene, problem.start, problem.goal, seed=3, smooth=False,
                      padding=0.002, step=0.2, resolution=2 * math.pi / 180, shortcut_attempts=10,
                      keep_trees=True)
    assert raw.status == "solved"
    out = tmp_path / "t.json"
    status, _, _ = run_cli("plan", "--problem", SEED_PROBLEM, "--seed", 3, "--no-smooth",
                           "--padding", 0.002, "--step", 0.2, "--resolution-deg", 2,
                           "--shortcut-attempts", 10, "--save-tree", "--out", out)
    assert status == 0
    doc = json.loads(out.read_text())
    assert raw.stats == doc["stats"]
    assert raw.positions.tolist() == [pt["positions"] for pt in doc["points"]]
    assert len(raw.trees) == len(doc["trees"]) == 2  # rrt-connect: from the start, the goal
    for (nodes, parents), tree in zip(raw.trees, doc["trees"]):
        assert nodes.tolist() == tree["nodes"] and parents == tree["parents"]
    smooth = urplan.plan(problem.scene, problem.start, problem.goal, seed=3)
    assert smooth.stats["waypoints"] < raw.stats["waypoints"]
    assert smooth.trees == []


def test_unknown_option_is_named(problem):
    with pytest.raises(urplan.InputError) as e:
        urplan.plan(problem.scene, problem.start, problem.goal, stepsize=0.1)
    assert str(e.value) == (
        "planner 'rrt-connect' has no setting 'stepsize'; its settings are: max_iterations, "
        "padding, resolution, shortcut_attempts, step, smooth, keep_trees")
    # A setting of another planner is refused too, not ignored.
    with pytest.raises(urplan.InputError, match="has no setting 'goal_bias'"):
        urplan.plan(problem.scene, problem.start, problem.goal, goal_bias=0.5)
    with pytest.raises(urplan.InputError) as e:
        urplan.plan(problem.scene, problem.start, problem.goal, planner="rrt", zeta=1.0)
    for known in ("step", "goal_tolerance", "padding", "resolution", "shortcut_attempts",
                  "smooth", "max_iterations", "goal_bias", "max_extend_steps"):
        assert known in str(e.value)


def test_planner_settings_describe_the_keywords():
    rrt = urplan.planner_settings("rrt")
    assert rrt["goal_bias"]["default"] == 0.3 and rrt["goal_bias"]["max"] == 1.0
    assert rrt["max_iterations"]["integer"] and not rrt["padding"]["integer"]
    assert set(urplan.planner_settings("pf")) >= {"zeta", "eta", "rho0", "d_star", "step",
                                                  "window", "walk_length", "joint_weight"}
    with pytest.raises(urplan.InputError, match="unknown planner 'x'; planners are: rrt"):
        urplan.planner_settings("x")


@pytest.mark.parametrize("options, message", [
    ({"padding": 2.0}, r"^planner setting 'padding' must be in \[0, 1\]$"),
    ({"padding": "a"}, r"^padding must be a number, got str$"),
    ({"step": float("nan")}, r"^planner setting 'step' must be in"),
    ({"smooth": 1}, r"^smooth must be True or False, got int$"),
    ({"max_iterations": 0}, r"^planner setting 'max_iterations' must be in \[1, "),
    ({"max_iterations": 1.5}, r"^max_iterations must be an integer, got float$"),
    ({"max_iterations": 500.0}, r"^max_iterations must be an integer, got float$"),
    ({"shortcut_attempts": True}, r"^shortcut_attempts must be an integer, got bool$"),
    ({"seed": -1}, r"^seed = -1 is not in"),
    ({"seed": 1.0}, r"^seed must be an integer, got float$"),
    ({"time_limit": 0}, r"^time_limit = 0.0 is not in \[0.001, 86400.0\]$"),
    ({"planner": "astar"}, r"^unknown planner 'astar'; planners are: rrt, rrt-connect, pf"),
])
def test_bad_options(problem, options, message):
    with pytest.raises(urplan.InputError, match=message):
        urplan.plan(problem.scene, problem.start, problem.goal, **options)


def test_potential_field_settings(problem):
    t = urplan.plan(problem.scene, problem.start, problem.goal, planner="pf", step=0.04,
                    window=30, max_iterations=20)
    # The file records the settings of the planner that ran, by their keys, and no other's.
    assert t.planner["step"] == 0.04 and t.planner["window"] == 30
    assert "goal_bias" not in t.planner and "pf" not in t.planner
    r = urplan.plan(problem.scene, problem.start, problem.goal, planner="rrt")
    assert r.planner["step"] == 0.05 and r.planner["goal_bias"] == 0.3  # rrt's own defaults


def test_bad_start_and_goal(problem):
    with pytest.raises(urplan.InputError, match=r"start must have shape \(6,\), got \(3,\)"):
        urplan.plan(problem.scene, [0, 0, 0], problem.goal)
    with pytest.raises(urplan.InputError, match=r"^goal: value 1 is not a finite number$"):
        urplan.plan(problem.scene, problem.start, [float("nan")] + [0] * 5)
    down = [-2.6, 1.2, 0.5, -1.5, -1.6, 0.0]  # into the table
    with pytest.raises(urplan.InputError) as e:
        urplan.plan(problem.scene, down, problem.goal)
    q = ",".join(map(repr, down))
    g = ",".join(map(repr, problem.goal.tolist()))
    assert str(e.value) == cli_error("plan", "--scene", problem.scene.path, "--start", q,
                                     "--goal", g, "--out", "/nonexistent/t.json")
    assert str(e.value).startswith("start is in collision")


def test_failed_search_is_a_status_not_an_error(problem):
    t = urplan.plan(problem.scene, problem.start, problem.goal, planner="rrt", max_iterations=1)
    assert t.status == "max_iterations"
    assert t.positions.shape == (0, 6) and t.time_from_start.shape == (0,)
    assert t.stats["status"] == "max_iterations"


def test_planners_are_listed():
    assert urplan.planners()[:3] == ["rrt", "rrt-connect", "pf"]


def test_ctrl_c_stops_planning(problem):
    # SIGINT in the middle of a search that would run for 20 s: KeyboardInterrupt within the
    # signal watch's 100 ms (and the search's next iteration).
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        urplan.plan(problem.scene, problem.start, problem.goal, planner="rrt", goal_bias=0.0,
                    time_limit=900.0)
    timer.join()
    # A safety net, far below the search's own 900 s: the verdict is the KeyboardInterrupt.
    assert time.monotonic() - t0 < 120.0
