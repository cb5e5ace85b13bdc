"""Poses as the pendant writes them: Scene.pose, Scene.ik and planning to a pose, against the
command line's answers, and their argument checks."""

import json

import numpy as np
import pytest

import urplan
from conftest import SEED_PROBLEM, SEED_SCENE, cli_json


def rotation(r):
    """The rotation matrix of a rotation vector (Rodrigues)."""
    r = np.asarray(r, dtype=float)
    angle = np.linalg.norm(r)
    if angle < 1e-12:
        return np.eye(3)
    k = r / angle
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def assert_same_pose(a, b, tol=1e-9):
    """Positions within tol [m], rotations within tol: near an angle of pi a rotation vector and
    its negative are the same rotation, so the vectors themselves are not compared."""
    np.testing.assert_allclose(a[:3], b[:3], atol=tol)
    np.testing.assert_allclose(rotation(a[3:]), rotation(b[3:]), atol=tol)


def pose_text(pose):
    return "p[" + ",".join(repr(float(v)) for v in pose) + "]"


def test_pose_is_fks_pose(scene, problem):
    status, doc = cli_json("fk", "--problem", SEED_PROBLEM)
    assert status == 0
    np.testing.assert_allclose(scene.pose(problem.goal), doc["goal"]["pose"], atol=1e-15)
    # The flange, too.
    status, doc = cli_json("fk", "--problem", SEED_PROBLEM, "--site", "flange")
    np.testing.assert_allclose(scene.pose(problem.goal, site="flange"), doc["goal"]["pose"],
                               atol=1e-15)


def test_ik_matches_the_cli(scene, problem):
    pose = scene.pose(problem.goal)
    result = scene.ik(pose, near=problem.start)
    status, doc = cli_json("ik", "--scene", SEED_SCENE, "--pose", pose_text(pose), "--near",
                           ",".join(repr(float(v)) for v in problem.start))
    assert status == 0
    assert result["method"] == doc["method"] == "closed-form"
    assert len(result["solutions"]) == len(doc["solutions"])
    np.testing.assert_allclose(result["solutions"][0]["q"], doc["solutions"][0]["q"], atol=1e-12)
    # The nearest collision-free solution is the seed goal itself.
    np.testing.assert_allclose(result["solutions"][0]["q"], problem.goal, atol=1e-9)
    assert result["solutions"][0]["valid"]


def test_numeric_solver_on_request(scene, problem):
    pose = scene.pose(problem.goal)
    result = scene.ik(pose, numeric=True, near=problem.goal)
    assert result["method"] == "numeric"
    np.testing.assert_allclose(result["solutions"][0]["q"], problem.goal, atol=1e-8)


def test_ik_in_the_world_frame_and_millimetres(scene, problem):
    base = scene.pose(problem.goal)
    mm = list(base)
    mm[:3] = [v * 1000 for v in base[:3]]
    a = scene.ik(pose_text(base))
    b = scene.ik(mm, mm=True)
    assert len(a["solutions"]) == len(b["solutions"]) > 0
    pos, quat = scene.fk(problem.goal)
    w = scene.ik(list(pos) + [0, 0, 0], frame="world")  # some orientation: solutions or none
    assert w["frame"] == "world"


def test_plan_to_a_pose_ends_on_it(scene, problem):
    pose = scene.pose(problem.goal)
    t = urplan.plan(scene, problem.start, pose_text(pose))
    assert t.status == "solved"
    assert_same_pose(scene.pose(t.positions[-1]), pose)
    assert t.problem["goal_pose"]["branch"] == "nearest"
    assert urplan.verify(scene, t)["verified"]
    any_branch = urplan.plan(scene, problem.start, pose_text(pose), goal_branch="any")
    assert any_branch.status == "solved"
    assert_same_pose(scene.pose(any_branch.positions[-1]), pose)
    # The same seed, the same path.
    again = urplan.plan(scene, problem.start, pose_text(pose))
    np.testing.assert_array_equal(again.positions, t.positions)


def test_a_pose_problem(tmp_path, scene, problem):
    pose = scene.pose(problem.goal)
    path = tmp_path / "pose.json"
    path.write_text(json.dumps({"scene": str(SEED_SCENE), "start_deg": [-150, -80, 75, -85, -90, 0],
                                "goal_pose": {"pose": list(map(float, pose)), "branch": "any"}}))
    p = urplan.load_problem(path)
    assert p.goal is None
    assert p.goal_pose["branch"] == "any" and p.goal_pose["frame"] == "base"
    t = urplan.plan(p.scene, p.start, p.goal_pose)
    assert t.status == "solved"
    assert urplan.verify(p.scene, t, problem=path)["verified"]


@pytest.mark.parametrize("call, message", [
    (lambda s, p: s.ik("p[0.4,0.2,0.3,0,3.14]"), "pose has 5 values; expected 6"),
    (lambda s, p: s.pose([0, 0, 0, 0, 0]), r"q must have shape \(6,\)"),
    (lambda s, p: s.pose([0, 0, 9, 0, 0, 0]), "outside"),
    (lambda s, p: s.ik([0.4, float("nan"), 0.3, 0, 3.14, 0]), "value 2 is not a finite number"),
    (lambda s, p: s.ik("p[0.4,0.2,0.3,0,70,0]"), "rad long"),
    (lambda s, p: s.ik("p[0.4,0.2,0.3,0,3.14,0]", frame="tool"), "'tool' is not a frame"),
    (lambda s, p: s.ik("p[0.4,0.2,0.3,0,3.14,0]", site="nose"), "'nose' is neither a site"),
    (lambda s, p: urplan.plan(s, p.start, "p[0.4,0.2,0.3,0,3.14,0]", planner="rrt",
                              goal_branch="any"), "planner 'rrt' plans to one goal"),
    (lambda s, p: urplan.plan(s, p.start, "p[2,0,0.3,0,3.14,0]"), "out of reach"),
    (lambda s, p: urplan.plan(s, p.start, p.goal, goal_branch="any"), "goal_branch is for a goal"),
    (lambda s, p: urplan.plan(s, p.start, {"pose": [0] * 6, "units": "mm"}), "unknown key 'units'"),
])
def test_bad_input_is_named(scene, problem, call, message):
    with pytest.raises(urplan.InputError, match=message.replace("[", r"\[")):
        call(scene, problem)
