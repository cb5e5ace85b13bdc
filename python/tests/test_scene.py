"""Scene, check and fk against the command line's answers, and the argument checks."""

import math
import subprocess
import sys

import numpy as np
import pytest

import urplan
from conftest import SEED_PROBLEM, SEED_SCENE, SOURCE_DIR, cli_error, cli_json

# The arm pointing down into the table: in collision (elbow and wrist against the table top).
IN_COLLISION = [-2.6, 1.2, 0.5, -1.5, -1.6, 0.0]


def test_import_does_not_load_numpy():
    code = "import sys, urplan; assert 'numpy' not in sys.modules, 'numpy imported'"
    subprocess.run([sys.executable, "-c", code], check=True, cwd="/")


def test_errors_form_a_hierarchy():
    assert issubclass(urplan.Error, Exception)
    assert issubclass(urplan.InputError, urplan.Error)
    assert issubclass(urplan.RenderError, urplan.InputError)
    assert issubclass(urplan.NotVerified, urplan.Error)
    assert not issubclass(urplan.NotVerified, urplan.InputError)


def test_scene_knows_its_arm(scene):
    assert scene.joint_names == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                 "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
    assert scene.tcp == "tcp"
    assert scene.lower.shape == (6,) and scene.upper.shape == (6,)
    assert np.all(scene.lower < scene.upper)


def test_problem_gives_scene_start_and_goal(problem):
    assert problem.start.dtype == np.float64 and problem.start.shape == (6,)
    np.testing.assert_allclose(np.degrees(problem.start), [-150, -80, 75, -85, -90, 0])
    np.testing.assert_allclose(np.degrees(problem.goal), [-275, -80, 75, -85, -90, 0])
    assert problem.scene.joint_names[0] == "shoulder_pan_joint"
    assert problem.scene is problem.scene


@pytest.mark.parametrize("q", ["start", "goal", "collision"])
def test_check_matches_cli(problem, q):
    config = {"start": problem.start, "goal": problem.goal,
              "collision": np.array(IN_COLLISION)}[q]
    r = problem.scene.check(config)
    _, doc = cli_json("check", "--scene", SEED_SCENE, "--q", ",".join(map(repr, config.tolist())))
    assert r.valid == doc["valid"]
    assert r.within_limits == doc["within_limits"]
    assert r.clearance == doc["clearance"]
    assert r.contacts == [(c["geom1"], c["geom2"]) for c in doc["contacts"]]
    assert r.contact_distances == [c["dist"] for c in doc["contacts"]]
    assert bool(r) == r.valid
    if q == "collision":
        assert not r.valid and r.contacts and r.clearance < 0
    else:
        assert r.valid and not r.contacts and r.clearance > 0


def test_check_with_padding(scene, problem):
    tight = scene.check(problem.start, padding=0.5)
    assert not tight.valid and tight.contacts
    assert scene.check(problem.start).valid  # the cached checker follows the padding
    with pytest.raises(urplan.InputError, match="padding"):
        scene.check(problem.start, padding=-1.0)


def test_check_outside_limits(scene):
    q = [0.0, 0.0, 10.0, 0.0, 0.0, 0.0]
    r = scene.check(q)
    assert not r.within_limits and not r.valid
    assert len(r.limit_violations) == 1 and r.limit_violations[0].startswith("elbow_joint = 10")


def test_fk_matches_cli(problem):
    for q in (problem.start, problem.goal):
        pos, quat = problem.scene.fk(q)
        _, doc = cli_json("fk", "--scene", SEED_SCENE, "--q", ",".join(map(repr, q.tolist())))
        assert pos.tolist() == doc["pos"] and quat.tolist() == doc["quat"]
        assert pos.shape == (3,) and quat.shape == (4,) and quat[0] >= 0


def test_fk_of_a_site(scene, problem):
    pos, quat = scene.fk(problem.start, site="flange")
    tcp, _ = scene.fk(problem.start)
    assert 0.1 < np.linalg.norm(tcp - pos) < 0.2  # the report's 0.15 m tool
    with pytest.raises(urplan.InputError, match="flange"):  # lists the model's sites
        scene.fk(problem.start, site="no_such_site")


def test_fk_outside_limits_is_bad_input(scene):
    with pytest.raises(urplan.InputError, match=r"^q: elbow_joint = 10"):
        scene.fk([0, 0, 10, 0, 0, 0])


def test_scene_options():
    flange = urplan.Scene(SEED_SCENE, tcp="flange")
    assert flange.tcp == "flange"
    # A TCP named but absent is refused at once, not at the first fk.
    with pytest.raises(urplan.InputError, match="no site or body named 'nothing' for the TCP"):
        urplan.Scene(SEED_SCENE, tcp="nothing")
    arm = urplan.Scene(SOURCE_DIR / "mjcf" / "ur5.xml", joints=[
        "shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
        "wrist_2_joint", "wrist_3_joint"])
    assert arm.joint_names[5] == "wrist_3_joint"
    with pytest.raises(urplan.InputError, match="expected 6"):
        urplan.Scene(SEED_SCENE, joints=["elbow_joint"])


@pytest.mark.parametrize("value, message", [
    ([0.0] * 5, r"q must have shape \(6,\), got \(5,\)"),
    # (N, 6) is a batch (test_python_native.py); other two-dimensional shapes are not.
    (np.zeros((2, 7)), r"q must have shape \(N, 6\), got \(2, 7\)"),
    (np.zeros((1, 2, 6)), r"q must have shape \(6,\), got \(1, 2, 6\)"),
    ([], r"q must have shape \(6,\), got \(0,\)"),
    (np.zeros(7), r"q must have shape \(6,\), got \(7,\)"),
    (3.0, r"q must be a sequence or array of shape \(6,\), got float"),
    ("0,0,0,0,0,0", r"q must be a sequence or array of shape \(6,\), got str"),
    ([0, 0, "a", 0, 0, 0], r"q\[2\] is not a number \(str\)"),
    ([0, 0, None, 0, 0, 0], r"q\[2\] is not a number \(NoneType\)"),
    ([0, 0, math.nan, 0, 0, 0], r"^q: value 3 is not a finite number$"),
    (np.array([0, 0, 0, 0, 0, np.inf]), r"^q: value 6 is not a finite number$"),
])
def test_bad_configurations_are_input_errors(scene, value, message):
    with pytest.raises(urplan.InputError, match=message):
        scene.check(value)
    with pytest.raises(urplan.InputError, match=message):
        scene.fk(value)


def test_any_sequence_of_six_numbers(scene, problem):
    expected = scene.check(problem.start).clearance
    for q in (problem.start.tolist(), tuple(problem.start), problem.start.astype(np.float32),
              list(map(np.float64, problem.start))):
        assert abs(scene.check(q).clearance - expected) < 1e-6
    assert scene.check([0, 0, 0, 0, 0, 0]).q.dtype == np.float64


def test_bad_files_give_the_cli_message(tmp_path):
    missing = tmp_path / "missing.xml"
    with pytest.raises(urplan.InputError) as e:
        urplan.Scene(missing)
    assert str(e.value) == cli_error("check", "--scene", missing, "--q", "0,0,0,0,0,0")
    garbage = tmp_path / "garbage.xml"
    garbage.write_text("<mujoco><worldbody><geom type='nonsense'/></worldbody></mujoco>")
    with pytest.raises(urplan.InputError) as e:
        urplan.Scene(str(garbage))
    assert str(e.value) == cli_error("check", "--scene", garbage, "--q", "0,0,0,0,0,0")
    bad_problem = tmp_path / "p.json"
    bad_problem.write_text('{"scene": "x.xml", "start": [0, 0, 0]}')
    with pytest.raises(urplan.InputError) as e:
        urplan.load_problem(bad_problem)
    assert str(e.value) == cli_error("check", "--problem", bad_problem)
    with pytest.raises(urplan.InputError, match="path must be a path"):
        urplan.Scene(42)


def test_problem_overrides(tmp_path):
    p = urplan.load_problem(SEED_PROBLEM, tcp="flange")
    assert p.scene.tcp == "flange"


def test_wrong_types_are_input_errors(problem):
    scene, q = problem.scene, problem.start
    cases = [
        (lambda: urplan.plan(scene, q, problem.goal, planner=5), "planner must be a str, got int"),
        (lambda: urplan.plan("scene.xml", q, q), "scene must be a urplan.Scene, got str"),
        (lambda: urplan.Scene(SEED_SCENE, tcp=3), "tcp must be a str, got int"),
        (lambda: urplan.Scene(SEED_SCENE, joints="abc"),
         "joints must be a list of six joint names, got str"),
        (lambda: urplan.load_problem(SEED_PROBLEM, joints=[1] * 6), r"joints\[0\] must be a str"),
        (lambda: scene.fk(q, site=1), "site must be a str, got int"),
        (lambda: scene.check(q, padding="a"), "padding must be a number, got str"),
        (lambda: urplan.load_trajectory("t.json", scene=3), "scene must be a urplan.Scene"),
        (lambda: urplan.Trajectory(None, [q]), "scene must be a urplan.Scene, got NoneType"),
    ]
    for call, message in cases:
        with pytest.raises(urplan.InputError, match=message):
            call()


def test_exclude_lets_a_urdf_arm_load_and_is_recorded():
    urdf = str(SOURCE_DIR / "tests" / "data" / "urdf_arm" / "arm6.urdf")
    # MuJoCo collides the base (welded to the world) with the shoulder, in every pose.
    with pytest.raises(urplan.InputError, match=r"--exclude base_link:shoulder_link"):
        urplan.Scene(urdf)
    for exclude in (["base_link:shoulder_link"], [("shoulder_link", "base_link")]):
        scene = urplan.Scene(urdf, exclude=exclude, tcp="wrist_3_link:0,0,0.1823")
        assert scene.check([0, -1.57, 1.57, -1.57, -1.57, 0]).valid
    with pytest.raises(urplan.InputError, match=r"no body named 'nope'"):
        urplan.Scene(urdf, exclude=["base_link:nope"])
    with pytest.raises(urplan.InputError, match=r"exclude\[0\] must be"):
        urplan.Scene(urdf, exclude=[3])
    problem = urplan.load_problem(SOURCE_DIR / "tests" / "data" / "urdf_arm" / "around_post.json")
    assert problem.scene.path.endswith("arm6.urdf")


def test_version_is_the_projects():
    cmake = (SOURCE_DIR / "CMakeLists.txt").read_text()
    assert f"project(urplan VERSION {urplan.__version__} " in cmake
