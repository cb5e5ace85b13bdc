"""The package's build backend (tools/python_build/urplan_build.py): an interpreter that cannot
build or run the package is refused before any build, saying which one is supported; a fresh
build goes outside the source tree."""

import os
import pathlib
import subprocess
import sys

from conftest import SOURCE_DIR

BACKEND = SOURCE_DIR / "tools" / "python_build"


def _backend(code, *flags, env=None):
    script = "import sys; sys.path.insert(0, %r); import urplan_build\n%s" % (str(BACKEND), code)
    return subprocess.run([sys.executable, *flags, "-c", script], capture_output=True, text=True,
                          env=env, timeout=600)


def test_an_interpreter_without_numpy_is_refused_saying_what_to_do(tmp_path):
    # -S: no site folders, so Debian's numpy (in dist-packages) cannot be imported.
    r = _backend("urplan_build.prepare_metadata_for_build_wheel(%r)" % str(tmp_path), "-S")
    assert r.returncode != 0
    assert "numpy cannot be imported" in r.stderr
    assert sys.executable in r.stderr or "python" in r.stderr
    assert "/usr/bin/python3 -m venv --system-site-packages V" in r.stderr
    assert not any(tmp_path.iterdir())  # nothing half-written


def test_the_interpreter_that_runs_the_tests_is_accepted(tmp_path):
    r = _backend("print(urplan_build.prepare_metadata_for_build_wheel(%r))" % str(tmp_path))
    assert r.returncode == 0, r.stderr
    info = tmp_path / r.stdout.strip()
    assert (info / "METADATA").read_text().startswith("Metadata-Version: 2.1\nName: urplan\n")


def test_a_fresh_build_folder_is_outside_the_source_tree(tmp_path):
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path / "cache"))
    r = _backend("print(urplan_build._cache_build_dir())", env=env)
    assert r.returncode == 0, r.stderr
    folder = pathlib.Path(r.stdout.strip())
    assert folder.parent == tmp_path / "cache" / "urplan"
    assert SOURCE_DIR.resolve() not in folder.resolve().parents
    # One per source tree and interpreter: the same again for this tree.
    assert _backend("print(urplan_build._cache_build_dir())", env=env).stdout.strip() == str(folder)
