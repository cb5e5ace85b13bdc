"""Tasks from Python: Task.load, plan_task, export_urscript of a task result, the same as the CLI."""

import json
import os
import subprocess

import pytest

import urplan
from conftest import SOURCE_DIR

TASK = str(SOURCE_DIR / "mjcf" / "tasks" / "pick_place.json")


def test_a_task_plans_certifies_and_exports_as_the_cli_does(tmp_path):
    task = urplan.Task.load(TASK)
    assert task.steps[:5] == ["move", "line", "io", "sleep", "attach"]
    assert task.start.shape == (6,)
    scene = urplan.Scene(task.scene)
    result = urplan.plan_task(scene, task)
    assert result.certified, result.failure
    assert result.failure == ""
    steps = result.steps
    assert [s["kind"] for s in steps] == task.steps
    lifted = steps[5]
    assert lifted["kind"] == "line"
    assert lifted["certificate"]["carried"] == ["part"]
    assert lifted["certificate"]["pieces"] > 100
    assert lifted["certificate"]["max_distance_deviation_m"] < 0.001
    assert all(f["certify_ms"] >= 0 for f in result.figures)
    # The same file as `urplan task plan` writes (same seed, same result).
    out = tmp_path / "cli.json"
    subprocess.run([os.environ["URPLAN_BINARY"], "task", "plan", TASK, "--out", str(out)],
                   check=True, capture_output=True)
    assert json.loads(result.to_json())["steps"] == json.loads(out.read_text())["steps"]
    program = urplan.export_urscript(result, name="pick_place")
    assert program.startswith("def pick_place():")
    assert "movel(p[" in program and "set_tool_digital_out(0, True)" in program
    result.save(tmp_path / "py.json")
    assert json.loads((tmp_path / "py.json").read_text())["format"] == "urplan-task-result"


def test_bad_tasks_raise_python_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        urplan.Task.load(str(tmp_path / "absent.json"))
    bad = tmp_path / "bad.json"
    text = open(TASK).read().replace('"v": 0.1', '"v": -1', 1)
    bad.write_text(text.replace('"../scenes/', '"' + str(SOURCE_DIR / "mjcf" / "scenes") + "/"))
    with pytest.raises(ValueError, match=r"steps\[1\] \(line\): 'v' \(m/s\) must be positive"):
        urplan.Task.load(str(bad))
    task = urplan.Task.load(TASK)
    with pytest.raises(TypeError, match="task must be a urplan.Task"):
        urplan.plan_task(urplan.Scene(task.scene), TASK)
    result = urplan.plan_task(urplan.Scene(task.scene), task)
    with pytest.raises(ValueError, match="name 'bad name'"):
        urplan.export_urscript(result, name="bad name")
    with pytest.raises(TypeError, match="takes no trajectory"):
        urplan.export_urscript(result, "t.json")


def test_the_readme_task_example_runs(tmp_path):
    import re
    import sys
    text = (SOURCE_DIR / "README.md").read_text()
    section = text[text.index("\n## Tasks\n"):]
    section = section[:section.index("\n## ", 1)]
    (code,) = re.findall(r"```python\n(.*?)```", section, re.S)  # its task from urplan.data
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                          text=True, timeout=600, env=os.environ)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "True ['move', 'line', 'io', 'sleep', 'attach']"
    assert "movel(p[" in (tmp_path / "pick_place.script").read_text()


def colliding_goal(scene):
    """A configuration within the limits that is in collision (a move there cannot be planned)."""
    for lift in (1.2, 1.5, 2.0, -2.5):
        q = [0.0, lift, 0.0, 0.0, 0.0, 0.0]
        result = scene.check(q)
        if result.within_limits and not result.valid:
            return q
    raise AssertionError("no colliding configuration among the candidates")



def task_with_a_colliding_move(tmp_path, task, scene):
    """pick_place with its second move's goal in collision: a task that cannot be planned."""
    doc = json.loads(open(TASK).read())
    doc["scene"] = task.scene
    doc["steps"][6]["move"] = colliding_goal(scene)
    doc["steps"][6].pop("deg")
    bad = tmp_path / "collides.json"
    bad.write_text(json.dumps(doc))
    return urplan.Task.load(bad)


def test_a_move_that_cannot_be_planned_gives_an_uncertified_result(tmp_path):
    task = urplan.Task.load(TASK)
    scene = urplan.Scene(task.scene)
    failed = urplan.plan_task(scene, task_with_a_colliding_move(tmp_path, task, scene), seed=1)
    assert not failed.certified
    assert failed.failure.startswith("step 6 (move): invalid_goal: goal is in collision"), failed.failure
    steps = failed.steps
    assert [s["kind"] for s in steps] == task.steps
    # The steps before it are certified; the move that failed and those after have nothing.
    assert [("certificate" in s) for s in steps[:7]] == [True, True, False, False, False, True,
                                                          False]
    assert all("certificate" not in s for s in steps[7:])
    assert [f["index"] for f in failed.figures] == [0, 1, 5, 6]
    assert json.loads(failed.to_json())["summary"]["certified"] is False
    with pytest.raises(urplan.InputError, match="not certified"):
        urplan.export_urscript(failed)


def test_a_task_and_its_results_pickle_to_equal_ones(tmp_path):
    import pickle

    import numpy as np
    task = urplan.Task.load(TASK)
    again = pickle.loads(pickle.dumps(task))
    assert (again.path, again.scene, again.steps) == (task.path, task.scene, task.steps)
    np.testing.assert_array_equal(again.start, task.start)
    scene = urplan.Scene(task.scene)
    result = urplan.plan_task(scene, task, seed=1)
    assert result.certified, result.failure
    copy = pickle.loads(pickle.dumps(result))
    assert copy.to_json() == result.to_json()  # the same text, keys in the same order
    assert copy.steps == result.steps and copy.figures == result.figures
    assert (copy.certified, copy.failure, repr(copy)) == (True, "", repr(result))
    assert copy.steps[5]["certificate"]["carried"] == ["part"]
    assert urplan.export_urscript(copy, name="p") == urplan.export_urscript(result, name="p")
    import copy as copying
    assert copying.deepcopy(result).to_json() == copying.copy(result).to_json() == result.to_json()
    assert copying.deepcopy(task).steps == task.steps
    # The unpickled task plans as the loaded one (same seed, same result).
    assert urplan.plan_task(scene, again, seed=1).to_json() == result.to_json()
    # An uncertified result too: its failure and the steps it planned.
    failed = urplan.plan_task(scene, task_with_a_colliding_move(tmp_path, task, scene), seed=1)
    assert not failed.certified and failed.failure.startswith("step 6 (move): ")
    back = pickle.loads(pickle.dumps(failed))
    assert (back.certified, back.failure) == (False, failed.failure)
    assert back.to_json() == failed.to_json() and back.figures == failed.figures
    with pytest.raises(urplan.InputError, match="not certified"):
        urplan.export_urscript(back)
