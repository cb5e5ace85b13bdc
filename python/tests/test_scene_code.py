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


CUBE = np.array([[x, y, z] for x in (-0.05, 0.05) for y in (-0.05, 0.05) for z in (-0.05, 0.05)])


def write_stl(path, vertices, triangles):
    """A binary STL file of the triangles (indices into vertices)."""
    import struct
    data = bytearray(80) + struct.pack("<I", len(triangles))
    for tri in triangles:
        data += struct.pack("<3f", 0, 0, 0)
        for i in tri:
            data += struct.pack("<3f", *vertices[i])
        data += struct.pack("<H", 0)
    path.write_bytes(bytes(data))


def test_a_mesh_obstacle_blocks_what_it_covers(problem, tmp_path):
    seed = problem.scene
    pos, _ = seed.fk(problem.start)
    assert seed.check(problem.start).valid
    # A cube of 8 vertices (MuJoCo's hull of them) around the TCP at the start blocks it.
    blocked = seed.add_mesh(CUBE, pos, name="crate")
    check = blocked.check(problem.start)
    assert not check.valid and ("tool_col", "crate") in check.contacts
    assert seed.check(problem.start).valid and len(seed.obstacles) == 9
    crate = blocked.obstacles[-1]
    assert (crate["name"], crate["type"]) == ("crate", "mesh")
    np.testing.assert_allclose(crate["mesh"], CUBE)
    np.testing.assert_allclose(crate["pos"], pos, atol=1e-12)
    assert list(crate["quat"]) == [1, 0, 0, 0]
    # The same cube 3 m above does not; its name is the first mesh_N free.
    far = seed.add_mesh(CUBE.tolist(), [pos[0], pos[1], pos[2] + 3.0])
    assert far.check(problem.start).valid and far.obstacles[-1]["name"] == "mesh_1"
    # Turned by quat (w, x, y, z), read back as given.
    half = math.sqrt(0.5)
    turned = far.add_mesh(CUBE * [4, 1, 1], [0.6, -0.6, 1.6], quat=[half, 0, half, 0])
    assert [o["name"] for o in turned.obstacles[-2:]] == ["mesh_1", "mesh_2"]
    np.testing.assert_allclose(turned.obstacles[-1]["quat"], [half, 0, half, 0], atol=1e-12)
    # As a dict, read back and added again: the same file; a pickle keeps it.
    again = seed.with_obstacles([blocked.obstacles[-1]])
    assert again.path == blocked.path and again.obstacles == blocked.obstacles
    assert pickle.loads(pickle.dumps(blocked)).obstacles == blocked.obstacles
    # An STL file of the cube's 12 triangles: copied beside the scene, read back as that copy.
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1), (2, 3, 7),
             (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    stl = tmp_path / "cube.stl"
    write_stl(stl, CUBE, faces)
    from_file = seed.add_mesh(stl, pos, name="crate")
    assert not from_file.check(problem.start).valid
    copy = from_file.obstacles[-1]["mesh"]
    assert isinstance(copy, str) and copy.endswith(".stl") and copy != str(stl)
    assert open(copy, "rb").read() == stl.read_bytes()
    assert seed.add_mesh(stl, [pos[0], pos[1], pos[2] + 3.0]).check(problem.start).valid


@pytest.mark.parametrize("vertices, message", [
    (CUBE[:3], r"obstacles\[0\]\['mesh'\]: 3 vertices; a mesh needs at least 4"),
    (np.where(np.eye(8, 3) > 0, np.nan, CUBE), r"\['mesh'\]\[0, 0\] is not a finite number"),
    (CUBE.ravel(), r"\['mesh'\] must be vertices of shape \(N, 3\) or an STL file's path, "
                   r"got \(24,\)"),
    (CUBE[:, :2], r"must be vertices of shape \(N, 3\).*got \(8, 2\)"),
    (CUBE * [1, 1, 0], r"\['mesh'\]: the vertices lie in one plane"),
])
def test_bad_mesh_vertices_are_named(problem, vertices, message):
    with pytest.raises(urplan.InputError, match=message):
        problem.scene.add_mesh(vertices, [0.0, 0.0, 2.0])


def test_bad_mesh_arguments_are_named(problem, tmp_path):
    scene = problem.scene
    with pytest.raises(urplan.MissingFileError, match=r"\['mesh'\]: no file"):
        scene.add_mesh(tmp_path / "absent.stl", [0, 0, 2])
    (tmp_path / "cube.obj").write_text("v 0 0 0\n")
    with pytest.raises(urplan.InputError, match=r"is not an STL file \(.stl\)"):
        scene.add_mesh(tmp_path / "cube.obj", [0, 0, 2])
    with pytest.raises(urplan.InputError, match=r"\['pos'\] must have shape \(3,\)"):
        scene.add_mesh(CUBE, [0, 0])
    with pytest.raises(urplan.InputError, match=r"\['quat'\] is no rotation"):
        scene.add_mesh(CUBE, [0, 0, 2], quat=[0, 0, 0, 0])
    with pytest.raises(urplan.InputError, match=r"'size' is not a field of a mesh"):
        scene.with_obstacles([{"type": "mesh", "mesh": CUBE, "pos": [0, 0, 2], "size": 1}])
    with pytest.raises(urplan.InputError, match=r"a mesh needs 'pos'"):
        scene.with_obstacles([{"type": "mesh", "mesh": CUBE}])
    with pytest.raises(urplan.InputError, match=r"'obs_table': the scene has that name already"):
        scene.add_mesh(CUBE, [0, 0, 2], name="obs_table")
