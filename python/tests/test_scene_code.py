"""Scenes built in code: Scene.from_xml, with_obstacles and add_* (the edits `urplan scene add-*`
makes, one implementation under both), obstacles read back, the scene a file like any other."""

import math
import pickle

import numpy as np
import pytest

import urplan
from conftest import SEED_PROBLEM, cli_json, run_cli


def test_boxes_and_spheres_added_in_code_make_a_new_scene(problem, tmp_path):
    seed = problem.scene
    before = seed.obstacles
    assert len(before) == 9 and before[0]["type"] == "capsule"
    # A box where the TCP is at the start: the start is then in collision, in the new scene only.
    pos, _ = seed.fk(problem.start)
    boxed = seed.add_box(pos, [0.02, 0.02, 0.02], name="crate")
    assert boxed.path != seed.path and seed.obstacles == before
    assert not boxed.check(problem.start).valid and seed.check(problem.start).valid
    crate = boxed.obstacles[-1]
    assert crate["name"] == "crate" and crate["type"] == "box"
    np.testing.assert_allclose(crate["pos"], pos, atol=1e-12)
    np.testing.assert_allclose(crate["size"], [0.02] * 3)
    # Chained and in one call: the same file for the same content.
    two = seed.with_obstacles([
        {"type": "sphere", "pos": [0.6, 0.6, 1.6], "radius": 0.05},
        {"type": "capsule", "from": [0.6, -0.6, 1.5], "to": [0.6, -0.6, 1.7], "radius": 0.02},
        {"type": "cylinder", "from": [-0.6, 0.6, 1.5], "to": [-0.6, 0.6, 1.7], "radius": 0.02},
    ])
    assert [o["type"] for o in two.obstacles[-3:]] == ["sphere", "capsule", "cylinder"]
    assert seed.with_obstacles([{"type": "sphere", "pos": [0.6, 0.6, 1.6], "radius": 0.05}]).path \
        == seed.add_sphere([0.6, 0.6, 1.6], 0.05).path
    traj = urplan.plan(two, problem.start, problem.goal, seed=1)
    assert traj.status == "solved" and urplan.verify(two, traj)["verified"]
    # A code-built scene pickles (by its file) and its options stay.
    again = pickle.loads(pickle.dumps(boxed))
    assert again.path == boxed.path and again.obstacles == boxed.obstacles
    # The same edit as the command line's.
    out = tmp_path / "lab.xml"
    status, _ = cli_json("scene", "add-box", seed.path, "--pos", ",".join(map(repr, pos)),
                         "--size", "0.02,0.02,0.02", "--name", "crate", "--out", str(out))
    assert status == 0
    assert urplan.Scene(str(out)).obstacles == boxed.obstacles


def test_bad_obstacles_name_the_obstacle_and_field(scene):
    with pytest.raises(ValueError, match=r"obstacles\[0\]: type 'cone' is none of"):
        scene.with_obstacles([{"type": "cone"}])
    with pytest.raises(ValueError, match=r"obstacles\[1\]: a box needs 'size'"):
        scene.with_obstacles([{"type": "sphere", "pos": [0, 0, 2], "radius": 0.1},
                              {"type": "box", "pos": [0, 0, 2]}])
    with pytest.raises(ValueError, match=r"'colour' is not a field of a sphere"):
        scene.with_obstacles([{"type": "sphere", "pos": [0, 0, 2], "radius": 0.1, "colour": 1}])
    with pytest.raises(ValueError, match=r"\['pos'\]\[2\] is not a finite number"):
        scene.add_sphere([0, 0, math.nan], 0.1)
    with pytest.raises(ValueError, match=r"obstacles\[0\]: the half extents must be > 0 m"):
        scene.add_box([0, 0, 2], [0.1, -0.1, 0.1])
    with pytest.raises(ValueError, match="'obs_table'"):
        scene.add_sphere([0, 0, 2], 0.1, name="obs_table")  # a name the scene has
    with pytest.raises(TypeError, match="obstacles must be a list"):
        scene.with_obstacles("box")


def test_a_scene_from_xml_text_and_its_assets():
    text = open(urplan.data.path("seed_workspace.xml")).read().replace("../ur5/", "ur5/")
    scene = urplan.Scene.from_xml(text, assets=urplan.data.assets("ur5"))
    assert len(scene.obstacles) == 9
    problem = urplan.load_problem(SEED_PROBLEM)
    assert scene.check(problem.start).valid == problem.scene.check(problem.start).valid
    assert urplan.Scene.from_xml(text, assets=urplan.data.assets("ur5")).path == scene.path
    with pytest.raises(ValueError, match="'..' would leave its folder"):
        urplan.Scene.from_xml(text, assets={"../x.xml": "<mujoco/>"})
    with pytest.raises(ValueError, match="MuJoCo cannot load it"):
        urplan.Scene.from_xml(text)  # its includes are not given
    with pytest.raises(TypeError, match=r"assets\['a.xml'\] must be str or bytes"):
        urplan.Scene.from_xml(text, assets={"a.xml": 3})
    assert "ur5/ur5_arm.xml" in urplan.data.assets("ur5")
    with pytest.raises(FileNotFoundError, match="has no folder 'nope'"):
        urplan.data.assets("nope")
    # The command line takes the written file as any scene.
    status, _, err = run_cli("check", "--scene", scene.path, "--q",
                             ",".join(map(repr, problem.start)))
    assert status == 0, err
