"""Signatures, stubs and the package: every public function and method has a signature that
inspect and help() read, urplan/__init__.pyi declares exactly the module's names and parameters,
mypy --strict accepts a typed use of them (when Debian's python3-mypy is installed), and the
package installs offline into a venv with pip, its metadata version the CMake version."""

import ast
import importlib.util
import inspect
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import urplan
from conftest import SOURCE_DIR

STUB = SOURCE_DIR / "python" / "urplan" / "__init__.pyi"


def public_callables():
    for name in urplan.__all__:
        obj = getattr(urplan, name)
        if inspect.isclass(obj):
            if issubclass(obj, BaseException):
                continue
            for key, value in vars(obj).items():
                if key.startswith("_") and key != "__init__":
                    continue
                if callable(value) and not isinstance(value, property):
                    if key == "__init__" and not inspect.signature(value).parameters.get("path") \
                            and "scene" not in inspect.signature(value).parameters:
                        continue  # no constructor from Python (pybind11's "*args, **kwargs")
                    yield name + "." + key, value
        elif callable(obj):
            yield name, obj


def stub_functions():
    tree = ast.parse(STUB.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            out.setdefault(node.name, node)
        elif isinstance(node, ast.ClassDef):
            out[node.name] = node
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    decorators = [getattr(d, "id", None) for d in item.decorator_list]
                    if "property" not in decorators:
                        out.setdefault(node.name + "." + item.name, item)
    return out


def test_every_public_function_and_method_has_a_signature():
    missing = []
    for name, fn in public_callables():
        try:
            inspect.signature(fn)
        except (ValueError, TypeError):
            missing.append(name)
    assert missing == []
    assert str(inspect.signature(urplan.plan)) == (
        "(scene, start, goal, planner='rrt-connect', seed=1, time_limit=5.0, **options)")
    scene = urplan.Scene(str(SOURCE_DIR / "mjcf" / "scenes" / "seed_workspace.xml"))
    assert str(inspect.signature(scene.check)) == "(q, padding=0.0, deg=False)"
    assert str(inspect.signature(urplan.Scene)) == "(path, tcp=None, joints=None, exclude=None)"


def test_the_stubs_declare_the_modules_names_and_parameters():
    stubs = stub_functions()
    tree = ast.parse(STUB.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    declared |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign)
                 for t in [n.target] if isinstance(t, ast.Name)}
    assert set(urplan.__all__) <= declared | {"have_render"}
    for name, fn in public_callables():
        assert name in stubs, name + " is not in __init__.pyi"
        runtime = [p for p in inspect.signature(fn).parameters.values()]
        stub = stubs[name].args
        names = [a.arg for a in stub.posonlyargs + stub.args + stub.kwonlyargs]
        if "." in name and not isinstance(inspect.getattr_static(
                getattr(urplan, name.split(".")[0]), name.split(".")[1]), staticmethod):
            names = names[1:] if names and names[0] == "self" else names
            runtime = [p for p in runtime if p.name != "self"]
        want = [p.name for p in runtime if p.kind not in (p.VAR_KEYWORD, p.VAR_POSITIONAL)]
        assert names == want, "%s: stub %s, module %s" % (name, names, want)
        assert (stub.kwarg is not None) == any(p.kind == p.VAR_KEYWORD for p in runtime), name


@pytest.mark.skipif(importlib.util.find_spec("mypy") is None,
                    reason="mypy is not installed (Debian: python3-mypy): the stubs are checked "
                           "against the module only")
def test_mypy_strict_accepts_a_typed_use(tmp_path):
    example = tmp_path / "typed_example.py"
    example.write_text(
        "import numpy as np\n"
        "import numpy.typing as npt\n"
        "import urplan\n\n"
        "def run(scene_path: str) -> float:\n"
        "    scene = urplan.Scene(scene_path)\n"
        "    result: urplan.CheckResult = scene.check([0.0, -1.57, 1.57, 0.0, 0.0, 0.0])\n"
        "    traj: urplan.Trajectory = urplan.plan(scene, result.q, result.q, seed=2)\n"
        "    positions: npt.NDArray[np.float64] = traj.positions\n"
        "    text: str = urplan.export_urscript(scene, traj)\n"
        "    task = urplan.Task.load('mjcf/tasks/pick_place.json')\n"
        "    done: urplan.TaskResult = urplan.plan_task(scene, task)\n"
        "    return float(result.clearance) + len(text) + positions.size + len(done.steps)\n")
    proc = mypy_strict(tmp_path, [example])
    assert proc.returncode == 0, proc.stdout + proc.stderr


def mypy_strict(tmp_path, files):
    """mypy --strict on the files against the package's stubs (python/urplan/__init__.pyi)."""
    env = dict(os.environ, MYPYPATH=str(SOURCE_DIR / "python"))
    return subprocess.run([sys.executable, "-m", "mypy", "--strict", "--cache-dir",
                           str(tmp_path / "cache"), *map(str, files)], capture_output=True,
                          text=True, env=env, cwd=tmp_path)


needs_mypy = pytest.mark.skipif(importlib.util.find_spec("mypy") is None,
                                reason="mypy is not installed (Debian: python3-mypy)")


def stub_property(cls, name):
    """The return annotation of a property in __init__.pyi, as written."""
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.ClassDef) and node.name == cls:
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and item.name == name:
                    return ast.unparse(item.returns)
    raise AssertionError(cls + "." + name + " is not in __init__.pyi")


def test_trajectory_trees_are_what_the_stub_says(problem):
    assert stub_property("Trajectory", "trees") == (
        "List[Tuple[npt.NDArray[np.float64], List[int]]]")
    traj = urplan.plan(problem.scene, problem.start, problem.goal, seed=3, smooth=False,
                       keep_trees=True)
    assert traj.status == "solved"
    trees = traj.trees
    assert type(trees) is list and len(trees) == 2  # rrt-connect: from the start, the goal
    for tree in trees:
        assert type(tree) is tuple and len(tree) == 2
        nodes, parents = tree
        assert isinstance(nodes, np.ndarray) and nodes.dtype == np.float64
        assert nodes.ndim == 2 and nodes.shape[1] == 6 and nodes.shape[0] >= 1
        assert type(parents) is list and len(parents) == nodes.shape[0]
        assert all(type(p) is int for p in parents)
        assert all(-1 <= p < i for i, p in enumerate(parents))  # a parent comes before its child
    # Without keep_trees: an empty list, not None.
    assert urplan.plan(problem.scene, problem.start, problem.goal, seed=3).trees == []


@needs_mypy
def test_mypy_strict_accepts_typical_use_of_the_trees(tmp_path):
    example = tmp_path / "trees_example.py"
    example.write_text(
        "import numpy as np\n"
        "import numpy.typing as npt\n"
        "import urplan\n\n"
        "def tree_sizes(traj: urplan.Trajectory) -> list[int]:\n"
        "    sizes: list[int] = []\n"
        "    for nodes, parents in traj.trees:\n"
        "        q: npt.NDArray[np.float64] = nodes\n"
        "        roots = [i for i, p in enumerate(parents) if p < 0]\n"
        "        parents.append(0)\n"
        "        sizes.append(q.shape[0] + len(roots))\n"
        "    return sizes\n")
    proc = mypy_strict(tmp_path, [example])
    assert proc.returncode == 0, proc.stdout + proc.stderr
    # A use the stub must refuse: the parents are a list, not an array.
    wrong = tmp_path / "trees_wrong.py"
    wrong.write_text("import urplan\n\n"
                     "def f(traj: urplan.Trajectory) -> int:\n"
                     "    return int(traj.trees[0][1].shape[0])\n")
    proc = mypy_strict(tmp_path, [wrong])
    assert proc.returncode == 1 and '"List[int]" has no attribute "shape"' in proc.stdout, \
        proc.stdout + proc.stderr


def test_the_package_installs_into_a_venv_with_its_version(tmp_path):
    version = re.search(r"project\(urplan VERSION ([0-9.]+)",
                        (SOURCE_DIR / "CMakeLists.txt").read_text()).group(1)
    assert urplan.__version__ == version
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = str(venv / "bin" / "python")
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    build = pathlib.Path(os.environ.get("URPLAN_BINARY", SOURCE_DIR / "build" / "urplan")).parent
    env["URPLAN_BUILD_DIR"] = str(build)
    proc = subprocess.run([python, "-m", "pip", "install", "-q", "--no-build-isolation",
                           "--no-index", str(SOURCE_DIR)], capture_output=True, text=True,
                          env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    proc = subprocess.run(
        [python, "-c", "import importlib.metadata as m, urplan, pathlib; "
                       "print(m.version('urplan'), urplan.__version__, "
                       "pathlib.Path(urplan.__file__).with_name('py.typed').exists(), "
                       "m.requires('urplan'))"],
        capture_output=True, text=True, env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split(" ", 3)[:3] == [version, version, "True"]
    assert "numpy" in proc.stdout
    # The README's Python example, as written, from the installed package outside the tree: its
    # models come with it (urplan.data).
    from test_readme import readme_example
    proc = subprocess.run([python, "-c", readme_example()], capture_output=True, text=True,
                          env=env, cwd=tmp_path, timeout=1200)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[1].startswith("solved (")
    proc = subprocess.run([python, "-c", "import urplan; print(urplan.data.path('seed.json'))"],
                          capture_output=True, text=True, env=env, cwd=tmp_path)
    assert proc.returncode == 0 and "site-packages" in proc.stdout, proc.stdout + proc.stderr


def test_an_interpreter_without_numpy_gets_one_clear_import_error():
    package = pathlib.Path(urplan.__file__).parent.parent
    code = ("import sys; sys.path = [p for p in sys.path if 'dist-packages' not in p "
            "and 'site-packages' not in p]; sys.path.insert(0, %r); import urplan" % str(package))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 1
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: urplan needs numpy, which %s cannot find" % sys.executable)
    assert "apt-get install python3-numpy" in last


# Python examples in the documents that mypy does not check, each with the reason (none now).
UNCHECKED_EXAMPLES = {}


def document_examples():
    """Every ```python block of README.md and docs/*.md as (name, code). A block that does not
    import urplan continues the document's previous block (README's batches use its scene): it
    is checked after the blocks it continues."""
    out = []
    for doc in [SOURCE_DIR / "README.md", *sorted((SOURCE_DIR / "docs").glob("*.md"))]:
        text = doc.read_text()
        before = ""
        for match in re.finditer(r"^```python\n(.*?)^```", text, re.S | re.M):
            code = match.group(1)
            line = text.count("\n", 0, match.start()) + 1
            name = "%s_%d" % (re.sub(r"\W", "_", doc.stem.lower()), line)
            if "import urplan" not in code:
                code = before + code
            before = code
            out.append((name, code))
    return out


def test_the_documents_have_python_examples():
    names = [name for name, _ in document_examples()]
    assert len([n for n in names if n.startswith("readme_")]) >= 3, names
    assert any(n.startswith("manual_") for n in names), names
    assert set(UNCHECKED_EXAMPLES) <= set(names)


@needs_mypy
def test_mypy_strict_accepts_every_python_example_of_the_documents(tmp_path):
    files = []
    for name, code in document_examples():
        if name in UNCHECKED_EXAMPLES:
            continue
        path = tmp_path / ("example_%s.py" % name)
        path.write_text(code)
        files.append(path)
    proc = mypy_strict(tmp_path, files)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Success: no issues found in %d source files" % len(files) in proc.stdout
