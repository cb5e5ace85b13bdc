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


def test_a_task_from_a_dict_is_the_task_its_file_holds(tmp_path, monkeypatch):
    import pickle

    import numpy as np
    loaded = urplan.Task.load(TASK)
    doc = json.loads(open(TASK).read())
    task = urplan.Task.from_dict(doc, base=SOURCE_DIR / "mjcf" / "tasks")
    assert task.path == "(a task dict)"
    assert (task.scene, task.steps) == (loaded.scene, loaded.steps)
    np.testing.assert_array_equal(task.start, loaded.start)
    scene = urplan.Scene(loaded.scene)
    a = urplan.plan_task(scene, task, seed=2)
    b = urplan.plan_task(scene, loaded, seed=2)
    assert a.certified and b.certified, (a.failure, b.failure)
    assert a.steps == b.steps
    ja, jb = json.loads(a.to_json()), json.loads(b.to_json())
    assert (ja.pop("task"), jb.pop("task")) == ("(a task dict)", TASK)
    assert ja == jb
    # The same program but for the header line naming the task and the stamp that hashes it.
    pa, pb = (urplan.export_urscript(r, name="p").splitlines() for r in (a, b))
    assert ("  # task: (a task dict)" in pa) and ("  # task: " + TASK in pb)
    differ = [i for i, (x, y) in enumerate(zip(pa, pb)) if x != y]
    assert len(pa) == len(pb) and len(differ) == 2, differ
    assert all("# task: " in pa[i] or "stamp: " in pa[i] for i in differ), [pa[i] for i in differ]
    # The relative scene from the working folder by default; numpy values and tuples are JSON.
    monkeypatch.chdir(SOURCE_DIR / "mjcf" / "tasks")
    doc["start_deg"] = np.array(doc["start_deg"])
    doc["steps"][0]["move"] = tuple(np.float64(x) for x in doc["steps"][0]["move"])
    doc["steps"][2]["io"]["value"] = np.bool_(True)
    doc["seed"] = np.int64(1)
    here = urplan.Task.from_dict(doc)
    assert (here.scene, here.steps) == (loaded.scene, loaded.steps)
    np.testing.assert_array_equal(here.start, loaded.start)
    assert urplan.plan_task(scene, here, seed=2).steps == a.steps
    # A dict task pickles as a file's does.
    back = pickle.loads(pickle.dumps(here))
    assert (back.path, back.scene, back.steps) == (here.path, here.scene, here.steps)


@pytest.mark.parametrize("edit, error, message", [
    (lambda d: d.pop("scene"), urplan.InputError, r"field 'scene' \(path of the MJCF scene\)"),
    (lambda d: d.update(sped=1), urplan.InputError, r"unknown field 'sped'"),
    (lambda d: d["steps"][1].update(v=-1), urplan.InputError,
     r"steps\[1\] \(line\): 'v' \(m/s\) must be positive"),
    (lambda d: d["steps"][3].update(sleep=float("nan")), urplan.InputError,
     r"^task\['steps'\]\[3\]\['sleep'\] is not a finite number$"),
    (lambda d: d.update(seed=object()), urplan.ArgumentTypeError,
     r"^task\['seed'\] is a object, which a task file cannot hold"),
    (lambda d: d["steps"][2]["io"].update({0: True}), urplan.InputError,
     r"^task\['steps'\]\[2\]\['io'\]: the key 0 is not a str$"),
    (lambda d: d.update(seed=2 ** 70), urplan.InputError, r"^task\['seed'\] is out of range$"),
])
def test_bad_task_dicts_name_the_key(edit, error, message):
    doc = json.loads(open(TASK).read())
    edit(doc)
    with pytest.raises(error, match=message):
        urplan.Task.from_dict(doc, base=SOURCE_DIR / "mjcf" / "tasks")


def test_a_task_dict_must_be_a_dict():
    with pytest.raises(urplan.ArgumentTypeError, match=r"task must be a dict .*, got list"):
        urplan.Task.from_dict([TASK])
    with pytest.raises(urplan.ArgumentTypeError, match=r"base must be a path"):
        urplan.Task.from_dict(json.loads(open(TASK).read()), base=3)
