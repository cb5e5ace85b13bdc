"""Trajectory files, verify() and export_urscript(): the command line's files and reports."""

import numpy as np
import pytest

import urplan
from conftest import SEED_PROBLEM, cli_error, cli_json, run_cli


@pytest.fixture(scope="module")
def cli_file(tmp_path_factory, problem):
    """The seed plan as `urplan plan` writes it (scene, start, goal given directly), with CSV."""
    folder = tmp_path_factory.mktemp("cli")
    out, csv = folder / "t.json", folder / "t.csv"
    status, _, err = run_cli("plan", "--scene", problem.scene.path,
                             "--start", ",".join(map(repr, problem.start.tolist())),
                             "--goal", ",".join(map(repr, problem.goal.tolist())),
                             "--seed", 1, "--time-limit", 900, "--out", out, "--csv", csv)
    assert status == 0, err
    return out, csv


def test_save_writes_the_cli_file(tmp_path, solved, cli_file):
    out, csv = tmp_path / "py.json", tmp_path / "py.csv"
    solved.save(out, csv=csv)
    assert out.read_bytes() == cli_file[0].read_bytes()
    assert csv.read_bytes() == cli_file[1].read_bytes()
    assert solved.to_json() == out.read_text()
    assert solved.timing["model"] == "movej" and solved.timing["a"] == 1
    assert solved.planner["name"] == "rrt-connect" and solved.planner["seed"] == 1
    assert solved.problem["scene"] == solved.scene.path
    assert solved.source == ""


def test_load_trajectory(scene, solved, cli_file):
    t = urplan.load_trajectory(cli_file[0], scene)
    assert t.status == "solved" and t.source == str(cli_file[0]) and t.scene is scene
    np.testing.assert_array_equal(t.positions, solved.positions)
    np.testing.assert_array_equal(t.time_from_start, solved.time_from_start)
    assert t.stats == solved.stats and t.duration == solved.duration
    # Without a scene: the one the file records.
    alone = urplan.load_trajectory(str(cli_file[0]))
    assert alone.scene.path == scene.path and alone.scene.joint_names == scene.joint_names


def test_load_trajectory_finds_the_problem(tmp_path, scene):
    out = tmp_path / "p.json"
    status, _, _ = run_cli("plan", "--problem", SEED_PROBLEM, "--out", out)
    assert status == 0
    t = urplan.load_trajectory(out)
    assert t.problem["problem"] == str(SEED_PROBLEM)
    assert t.scene.joint_names == scene.joint_names


def test_bad_trajectory_files(tmp_path, scene):
    bare = tmp_path / "bare.json"
    bare.write_text('{"format": "urplan-trajectory", "version": 1, '
                    '"points": [{"positions": [0, 0, 0, 0, 0, 0]}]}')
    with pytest.raises(urplan.InputError, match="records no scene"):
        urplan.load_trajectory(bare)
    assert urplan.load_trajectory(bare, scene).status == "unknown"
    other = tmp_path / "other.json"
    other.write_text('{"format": "urplan-trajectory", "version": 1, "joint_names": '
                     '["a", "b", "c", "d", "e", "f"], "points": [{"positions": [0,0,0,0,0,0]}]}')
    with pytest.raises(urplan.InputError) as e:
        urplan.load_trajectory(other, scene)
    assert str(e.value) == cli_error("verify", "--scene", scene.path, other)
    with pytest.raises(urplan.InputError, match="not valid JSON"):
        (tmp_path / "x.json").write_text("{")
        urplan.load_trajectory(tmp_path / "x.json", scene)


def test_verify_is_the_cli_report(scene, solved, cli_file):
    status, doc = cli_json("verify", "--scene", scene.path, cli_file[0])
    assert status == 0
    assert urplan.verify(scene, solved) == doc
    assert urplan.verify(scene, cli_file[0]) == doc  # a file's path
    status, doc = cli_json("verify", "--scene", scene.path, cli_file[0], "--clearance", 0.0005,
                           "--problem", SEED_PROBLEM, "--v", 1.05, "--a", 1.4)
    report = urplan.verify(scene, solved, clearance=0.0005, problem=SEED_PROBLEM, v=1.05, a=1.4)
    assert report == doc and report["verified"]


def test_verify_refusals(scene, solved, cli_file, problem):
    status, doc = cli_json("verify", "--scene", scene.path, cli_file[0], "--clearance", 0.5)
    assert status == 1
    report = urplan.verify(scene, solved, clearance=0.5)
    assert report == doc and not report["verified"]
    assert report["violations"][0]["kind"] == "clearance"
    wrong_goal = urplan.verify(scene, solved, goal=problem.start)
    assert not wrong_goal["verified"] and wrong_goal["violations"][0]["kind"] == "goal"
    with pytest.raises(urplan.InputError, match="unknown verify option 'speed'"):
        urplan.verify(scene, solved, speed=1.0)
    with pytest.raises(urplan.InputError, match=r"clearance = 2.0 is not in \[0.0, 1.0\]"):
        urplan.verify(scene, solved, clearance=2.0)
    with pytest.raises(urplan.InputError, match="must be a Trajectory"):
        urplan.verify(scene, 42)


def test_export_is_the_cli_program(tmp_path, scene, solved, cli_file):
    script = tmp_path / "p.script"
    status, _, err = run_cli("export", "--scene", scene.path, cli_file[0], "--out", script)
    assert status == 0, err
    loaded = urplan.load_trajectory(cli_file[0], scene)
    assert urplan.export_urscript(scene, loaded) == script.read_text()
    assert urplan.export_urscript(scene, cli_file[0]) == script.read_text()
    # In memory the header names no trajectory file; the motion is the same.
    text = urplan.export_urscript(scene, solved)
    assert "# trajectory: (in memory)" in text
    movej = [line for line in text.splitlines() if "movej" in line]
    assert movej == [line for line in script.read_text().splitlines() if "movej" in line]
    # The program reads back and verifies, as a file.
    (tmp_path / "py.script").write_text(text)
    report = urplan.verify(scene, tmp_path / "py.script", problem=SEED_PROBLEM)
    assert report["verified"] and report["program"]["stamp"] == "valid"


@pytest.mark.parametrize("options, flags", [
    ({"one_way": True, "sleep": 0.5, "name": "seed_move"},
     ["--one-way", "--sleep", 0.5, "--name", "seed_move"]),
    ({"bare": True, "a": 1.4, "v": 1.05}, ["--bare", "--a", 1.4, "--v", 1.05]),
    ({"r": 0.005, "clearance": 0.0005, "problem": SEED_PROBLEM},
     ["--r", 0.005, "--clearance", 0.0005, "--problem", SEED_PROBLEM]),
])
def test_export_options_are_the_cli_flags(tmp_path, scene, cli_file, options, flags):
    script = tmp_path / "p.script"
    status, _, err = run_cli("export", "--scene", scene.path, cli_file[0], "--out", script,
                             *flags)
    assert status == 0, err
    assert urplan.export_urscript(scene, cli_file[0], **options) == script.read_text()


def test_export_refusals(scene, solved):
    with pytest.raises(urplan.NotVerified) as e:
        urplan.export_urscript(scene, solved, clearance=0.5)
    assert str(e.value).startswith("not verified: ")
    assert e.value.report["verified"] is False and e.value.report["violations"]
    assert isinstance(e.value, urplan.Error)
    with pytest.raises(urplan.InputError, match="program name 'no way'"):
        urplan.export_urscript(scene, solved, name="no way")
    with pytest.raises(urplan.InputError, match=r"unknown export option 'loop'; export options "
                                                r"are: clearance, sleep, one_way, bare, start_guard, start_tolerance, "
                                                r"name"):
        urplan.export_urscript(scene, solved, loop=True)


def test_trajectory_from_positions(scene, solved, problem):
    t = urplan.Trajectory(scene, solved.positions.tolist())
    assert t.status == "unknown" and t.stats is None and t.duration is None
    assert len(t.time_from_start) == 0
    assert urplan.verify(scene, t)["verified"]
    straight = urplan.Trajectory(scene, [problem.start, problem.goal])
    report = urplan.verify(scene, straight)  # through the obstacle
    assert not report["verified"] and report["violations"][0]["kind"] == "collision"
    with pytest.raises(urplan.NotVerified):
        urplan.export_urscript(scene, straight)
    with pytest.raises(urplan.InputError, match=r"positions must have shape \(N, 6\) with N >= 1, "
                                                r"got \(6,\)"):
        urplan.Trajectory(scene, problem.start)
    with pytest.raises(urplan.InputError, match=r"^positions\[1\]: value 2 is not a finite"):
        urplan.Trajectory(scene, [[0] * 6, [0, float("nan"), 0, 0, 0, 0]])


def test_a_failed_plan_has_nothing_to_save(tmp_path, scene, problem):
    t = urplan.plan(scene, problem.start, problem.goal, planner="rrt", max_iterations=1)
    assert t.status == "max_iterations" and t.stats["status"] == "max_iterations"
    with pytest.raises(urplan.InputError, match="nothing to save"):
        t.save(tmp_path / "t.json")
    with pytest.raises(urplan.InputError, match="no points"):
        urplan.verify(scene, t)
    with pytest.raises(urplan.InputError, match="no points"):
        urplan.export_urscript(scene, t)


def six_joint_chain(path):
    """A bare arm of six hinges j1..j6 (not the UR5's joint names)."""
    body = ""
    for i in range(6, 0, -1):
        body = (f'<body name="l{i}" pos="0 0 0.2"><joint name="j{i}" axis="0 1 0"/>'
                f'<geom type="capsule" size="0.03" fromto="0 0 0 0 0 0.15"/>{body}</body>')
    path.write_text(f"<mujoco><worldbody>{body}</worldbody></mujoco>")
    return path


def test_trajectory_for_another_arm(tmp_path, scene, solved, cli_file):
    other = urplan.Scene(six_joint_chain(tmp_path / "chain.xml"))
    assert other.joint_names == ["j1", "j2", "j3", "j4", "j5", "j6"]
    message = ("the trajectory's joint_names (shoulder_pan_joint, shoulder_lift_joint, "
               "elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint) are not the scene's "
               "arm joints (j1, j2, j3, j4, j5, j6)")
    calls = [lambda: urplan.verify(other, solved), lambda: urplan.export_urscript(other, solved)]
    if urplan.have_render:
        calls.append(lambda: urplan.render(other, solved, width=16, height=16))
    for call in calls:
        with pytest.raises(urplan.InputError) as e:
            call()
        assert str(e.value) == message
    with pytest.raises(urplan.InputError) as e:  # a file: the reader's message
        urplan.load_trajectory(cli_file[0], other)
    assert str(e.value) == cli_error("verify", "--scene", other.path, cli_file[0])
