"""render(): arrays of the arm and of a trajectory's overview (the CLI's play --image picture)."""


import numpy as np
import pytest

import urplan
from conftest import SEED_PROBLEM, SEED_SCENE, run_cli

pytestmark = pytest.mark.skipif(not urplan.have_render, reason="built without URPLAN_RENDER")


def test_render_a_configuration(problem):
    img = urplan.render(problem.scene, problem.start, width=64, height=48)
    assert img.shape == (48, 64, 3) and img.dtype == np.uint8
    assert img.std() > 5  # not a blank picture
    moved = urplan.render(problem.scene, problem.goal, width=64, height=48)
    assert np.any(moved != img)
    free = urplan.render(problem.scene, problem.start, width=64, height=48, azimuth=120,
                         elevation=-30, distance=3.0, lookat=[0, 0, 0.5])
    assert np.any(free != img)


def test_overview_is_the_cli_picture(tmp_path, problem, solved):
    out = tmp_path / "t.json"
    status, _, _ = run_cli("plan", "--problem", SEED_PROBLEM, "--seed", 1, "--out", out)
    assert status == 0
    png = tmp_path / "t.png"
    status, _, err = run_cli("play", "--scene", SEED_SCENE, out, "--image", png, "--width", 160,
                             "--height", 120, "--quiet")
    assert status == 0, err
    img = urplan.render(problem.scene, solved, width=160, height=120)
    assert img.shape == (120, 160, 3)
    assert urplan.encode_png(img) == png.read_bytes()
    urplan.write_png(tmp_path / "py.png", img)
    assert (tmp_path / "py.png").read_bytes() == png.read_bytes()


@pytest.mark.parametrize("kwargs, error, message", [
    ({"width": 8}, urplan.InputError, r"width = 8 is not in \[16, 8192\]"),
    ({"zoom": 2}, urplan.InputError, r"unknown render option 'zoom'; render options are: "
                                     r"camera, azimuth, elevation, distance, lookat"),
    ({"lookat": [0, 0]}, urplan.InputError, r"lookat must have shape \(3,\), got \(2,\)"),
    ({"camera": "nope"}, urplan.RenderError, r"nope"),
    ({"camera": "overview", "azimuth": 3}, urplan.InputError, r"free camera"),
    ({"quality": "best"}, urplan.InputError, r"quality must be"),
])
def test_bad_render_options(problem, kwargs, error, message):
    with pytest.raises(error, match=message):
        urplan.render(problem.scene, problem.start, **kwargs)


def test_a_file_name_is_not_a_picture(problem):
    with pytest.raises(urplan.InputError, match=r"load_trajectory\(path, scene\)"):
        urplan.render(problem.scene, "t.json")


def test_failed_trajectory_cannot_be_drawn(problem):
    t = urplan.plan(problem.scene, problem.start, problem.goal, planner="rrt", max_iterations=1)
    with pytest.raises(urplan.InputError, match="no points"):
        urplan.render(problem.scene, t, width=32, height=32)


def test_png_arguments(tmp_path):
    with pytest.raises(urplan.InputError, match=r"shape \(height, width, 3\), dtype uint8, got "
                                                r"\(4, 4, 3\) float64"):
        urplan.encode_png(np.zeros((4, 4, 3)))
    with pytest.raises(urplan.InputError, match="got list"):
        urplan.write_png(tmp_path / "x.png", [[0, 0, 0]])
    data = urplan.encode_png(np.zeros((4, 5, 3), dtype=np.uint8))
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    with pytest.raises(urplan.InputError):
        urplan.write_png(tmp_path / "no" / "such" / "folder" / "x.png",
                         np.zeros((4, 5, 3), dtype=np.uint8))


def test_a_renderer_keeps_its_context_and_draws_what_render_draws(problem, solved):
    with urplan.Renderer(problem.scene, 96, 72, quality="fast") as renderer:
        assert (renderer.width, renderer.height) == (96, 72)
        first = renderer.render(problem.start)
        np.testing.assert_array_equal(
            first, urplan.render(problem.scene, problem.start, 96, 72, quality="fast"))
        # Many pictures on one context; degrees as any joints.
        for q in solved.positions:
            assert renderer.render(q).shape == (72, 96, 3)
        np.testing.assert_array_equal(renderer.render(np.degrees(problem.start), deg=True), first)
        assert renderer.render(solved).shape == (72, 96, 3)
    with pytest.raises(urplan.InputError, match="closed"):
        renderer.render(problem.start)


def png_size(data):
    """(width, height) from a PNG's IHDR chunk, which comes first after the signature."""
    import struct
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    length, kind, width, height = struct.unpack(">I4sII", data[8:24])
    assert (length, kind) == (13, b"IHDR")
    return width, height


def test_a_trajectory_shows_in_jupyter_as_its_overview_png(problem, solved):
    data = solved._repr_png_()
    assert isinstance(data, bytes) and png_size(data) == (640, 480)
    # The picture render(scene, trajectory) gives, at render's default size.
    picture = urplan.render(problem.scene, solved)
    assert picture.shape == (480, 640, 3)
    assert data == urplan.encode_png(picture)
    assert png_size(urplan.encode_png(urplan.render(problem.scene, solved, width=64,
                                                    height=32))) == (64, 32)


def test_repr_png_is_none_without_egl_or_points(monkeypatch, problem, solved):
    failed = urplan.plan(problem.scene, problem.start, problem.goal, planner="rrt",
                         max_iterations=1)
    assert len(failed) == 0 and failed._repr_png_() is None
    # No EGL display: None (IPython then shows the repr), where render() raises.
    monkeypatch.setenv("URPLAN_EGL_DEVICE", "999")
    with pytest.raises(urplan.RenderError, match="EGL device 999 does not exist"):
        urplan.render(problem.scene, solved)
    assert solved._repr_png_() is None
