"""Arrays as values: a trajectory's arrays are cached and read-only, sample() follows the movej
timing model, IK solutions are ndarrays."""

import numpy as np
import pytest

import urplan


def test_trajectory_arrays_are_cached_and_read_only(solved):
    positions = solved.positions
    assert positions is solved.positions
    assert not positions.flags.writeable
    with pytest.raises(ValueError):
        positions[0, 0] = 1.0
    assert solved.time_from_start is solved.time_from_start
    assert not solved.raw_path.flags.writeable
    assert not solved.scene.lower.flags.writeable


def test_sample_follows_the_movej_timing_model(solved):
    times, positions, velocities = solved.sample(0.004)
    assert times.shape == (positions.shape[0],) and velocities.shape == positions.shape
    assert times[0] == 0.0 and times[-1] == pytest.approx(solved.duration)
    assert np.all(np.diff(times) > 0)
    np.testing.assert_array_equal(positions[0], solved.positions[0])
    np.testing.assert_allclose(positions[-1], solved.positions[-1], atol=1e-12)
    assert np.abs(velocities[0]).max() == 0.0 and np.abs(velocities[-1]).max() == 0.0
    # The velocities are the positions' derivative (a = 1 rad/s^2: the midpoint rule's error is
    # at most a dt / 2 per joint), and no joint exceeds v = 1 rad/s.
    dt = np.diff(times)[:, None]
    midpoint = (velocities[1:] + velocities[:-1]) / 2
    assert np.abs(np.diff(positions, axis=0) / dt - midpoint).max() <= 0.004
    assert np.abs(velocities).max() <= 1.0 + 1e-12
    # At each waypoint's time the arm is at that waypoint.
    for k, t in enumerate(solved.time_from_start):
        i = int(np.argmin(np.abs(times - t)))
        if abs(times[i] - t) < 1e-12:
            np.testing.assert_allclose(positions[i], solved.positions[k], atol=1e-9)
    with pytest.raises(ValueError, match="dt"):
        solved.sample(0.0)


def test_ik_solutions_are_arrays(scene):
    report = scene.ik("p[0.06,-0.567,0.31,0.137,3.139,0]")
    assert report["solutions"]
    for s in report["solutions"]:
        assert isinstance(s["q"], np.ndarray) and s["q"].shape == (6,)


def test_deg_everywhere_joints_are_taken_in_degrees(problem):
    scene = problem.scene
    start_deg, goal_deg = np.degrees(problem.start), np.degrees(problem.goal)
    assert scene.check(start_deg, deg=True).valid
    assert scene.check(np.array([start_deg, goal_deg]), deg=True)["valid"].all()
    np.testing.assert_allclose(scene.pose(start_deg, deg=True), scene.pose(problem.start))
    np.testing.assert_allclose(scene.fk(start_deg, deg=True)[0], scene.fk(problem.start)[0])
    traj = urplan.plan(scene, start_deg, goal_deg, deg=True, seed=1)
    assert traj == urplan.plan(scene, problem.start, problem.goal, seed=1)
    many = urplan.plan_many(scene, [start_deg], [goal_deg], deg=True, seed=1)
    assert many[0] == traj
    np.testing.assert_allclose(urplan.Trajectory(scene, [start_deg], deg=True).positions[0],
                               problem.start)
    near = scene.ik("p[0.06,-0.567,0.31,0.137,3.139,0]", near=start_deg, deg=True)
    assert near["solutions"][0]["q_deg"].shape == (6,)
    # Messages speak the unit the values came in.
    with pytest.raises(ValueError, match=r"start: shoulder_pan_joint = 400° is outside"):
        urplan.plan(scene, [400, 0, 0, 0, 0, 0], goal_deg, deg=True)
    with pytest.raises(ValueError, match=r"start: shoulder_pan_joint = 10 is outside .* rad"):
        urplan.plan(scene, [10, 0, 0, 0, 0, 0], problem.goal)
    assert scene.check([400, 0, 0, 0, 0, 0], deg=True).limit_violations[0].endswith("360°]")
    with pytest.raises(ValueError, match="goal_branch 'x': give 'nearest' or 'any'"):
        urplan.plan(scene, problem.start, "p[0.06,-0.567,0.31,0.137,3.139,0]", goal_branch="x")
    with pytest.raises(ValueError, match="use planner='rrt-connect'"):
        urplan.plan(scene, problem.start, "p[0.06,-0.567,0.31,0.137,3.139,0]",
                    goal_branch="any", planner="rrt")


def test_six_numbers_with_pose_keywords_are_refused_not_read_as_a_pose(problem):
    with pytest.raises(ValueError, match="six numbers are joint values"):
        urplan.plan(problem.scene, problem.start, list(problem.goal), goal_frame="world")
    pose = "p[%s]" % ", ".join(str(x) for x in problem.scene.pose(problem.goal))
    assert urplan.plan(problem.scene, problem.start, pose, goal_frame="base").status == "solved"


def test_complex_numbers_are_refused_not_truncated(problem):
    scene = problem.scene
    with pytest.raises(TypeError, match="complex"):
        scene.check(np.array(problem.start, dtype=complex))
    with pytest.raises(TypeError, match=r"q\[0\] is a complex number"):
        scene.check([1 + 2j, 0, 0, 0, 0, 0])
    with pytest.raises(TypeError, match="holds complex numbers"):
        scene.check(np.zeros((3, 6), dtype=complex))


def test_a_problem_pickles_and_a_png_to_a_missing_folder_is_an_oserror(problem, tmp_path):
    import pickle
    again = pickle.loads(pickle.dumps(problem))
    assert again.path == problem.path
    np.testing.assert_array_equal(again.start, problem.start)
    assert again.scene.joint_names == problem.scene.joint_names
    if urplan.have_render:
        image = np.zeros((4, 4, 3), dtype=np.uint8)
        with pytest.raises(OSError, match="does not exist"):
            urplan.write_png(str(tmp_path / "absent" / "a.png"), image)
