"""The notebook-style example (python/examples/notebook.py), run as a user runs it: from a
scratch folder, its models from the package; and mypy --strict on it."""

import os
import pathlib
import subprocess
import sys

import urplan
from conftest import SOURCE_DIR

EXAMPLE = SOURCE_DIR / "python" / "examples" / "notebook.py"


def test_the_notebook_example_runs(tmp_path):
    proc = subprocess.run([sys.executable, str(EXAMPLE), str(tmp_path)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=1200, env=os.environ)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    out = proc.stdout.splitlines()
    assert out[0] == "obstacles: ['crate_a', 'crate_b']"
    statuses = eval(out[1].split(":", 1)[1])  # a dict of status -> rows
    assert sum(statuses.values()) == 100 and statuses.get("solved", 0) >= 1
    script = (tmp_path / "notebook.script").read_text()
    assert script.startswith("def urplan_program():") and "# urplan-stamp: " in script
    if urplan.have_render:
        assert (tmp_path / "notebook.png").read_bytes().startswith(b"\x89PNG")


def test_the_notebook_example_type_checks(tmp_path):
    env = dict(os.environ, MYPYPATH=str(SOURCE_DIR / "python"))
    proc = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--cache-dir",
                           str(tmp_path / "cache"), str(EXAMPLE)], capture_output=True,
                          text=True, env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
