"""The project's example models, shipped inside the package: the seed workspace and the other
scenes, their problems, the pick-and-place task and the UR5 they include (the repository's
mjcf/ folder, with its relative paths), so that examples run after a plain ``pip install``::

    import urplan
    problem = urplan.load_problem(urplan.data.path("seed.json"))
    scene = urplan.Scene(urplan.data.path("seed_workspace.xml"))

``path(name)`` takes a file name (``"seed.json"``, when only one file has it) or a path inside
mjcf/ (``"problems/seed.json"``); ``files()`` lists them all; ``root()`` is the folder;
``assets("ur5")`` gives a folder's files as ``Scene.from_xml`` takes them::

    scene = urplan.Scene.from_xml(text, assets=urplan.data.assets("ur5"))  # text includes
                                                                             # ur5/ur5_arm.xml
"""

import pathlib
from typing import Dict, List

_ROOT = pathlib.Path(__file__).resolve().parent / "mjcf"


def root() -> str:
    """The folder that holds the shipped models (mjcf/ of the repository)."""
    if not _ROOT.is_dir():  # pragma: no cover - a broken install
        raise FileNotFoundError("urplan's example models are not installed beside the package: %s"
                                % _ROOT)
    return str(_ROOT)


def files() -> List[str]:
    """Every shipped file, as a path relative to root() ("scenes/seed_workspace.xml", ...)."""
    base = pathlib.Path(root())
    return sorted(p.relative_to(base).as_posix() for p in base.rglob("*") if p.is_file())


def path(name: str) -> str:
    """The absolute path of a shipped file, by its name or its path inside mjcf/."""
    if not isinstance(name, str) or not name:
        raise TypeError("urplan.data.path(name): name must be a file name such as 'seed.json'")
    base = pathlib.Path(root())
    direct = base / name
    if "/" in name and direct.is_file():
        return str(direct)
    matches = [f for f in files() if f.rsplit("/", 1)[-1] == name or f == name]
    if len(matches) == 1:
        return str(base / matches[0])
    if not matches:
        raise FileNotFoundError("urplan.data has no file '%s'; it has: %s"
                                % (name, ", ".join(files())))
    raise ValueError("urplan.data: '%s' names %d files (%s): give its folder too, such as '%s'"
                     % (name, len(matches), ", ".join(matches), matches[0]))


def assets(folder: str) -> Dict[str, bytes]:
    """A shipped folder's files (such as "ur5", the UR5 the scenes include), by their path inside
    mjcf/ ("ur5/ur5_arm.xml", ...), as Scene.from_xml's assets."""
    base = pathlib.Path(root())
    inside = [f for f in files() if f.startswith(folder.rstrip("/") + "/")]
    if not inside:
        raise FileNotFoundError("urplan.data has no folder '%s'; its folders: %s"
                                % (folder, ", ".join(sorted({f.split("/")[0] for f in files()
                                                             if "/" in f}))))
    return {f: (base / f).read_bytes() for f in inside}
