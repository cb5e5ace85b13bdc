"""urplan for Python: collision-free motion planning for a UR5 (or any six-joint arm) in MuJoCo.

The same library as the ``urplan`` command line, in-process::

    import urplan
    problem = urplan.load_problem("mjcf/problems/seed.json")
    traj = urplan.plan(problem.scene, problem.start, problem.goal, seed=1, time_limit=2.0)
    traj.status, traj.positions.shape          # 'solved', (N, 6)
    problem.scene.check(problem.start).valid   # True
    urplan.verify(problem.scene, traj)["verified"]
    text = urplan.export_urscript(problem.scene, traj)   # raises NotVerified when it cannot be
    traj.save("seed.json")                     # the file `urplan plan --out` writes

Joint values are radians. Configurations go in as any sequence or ndarray of six numbers and
come out as numpy arrays (numpy is loaded when the first array is made). Everything urplan
refuses raises :class:`Error` (:class:`InputError` for bad input) with the command line's
message; planning, verification and rendering release the GIL, so threads plan side by side.
"""

import importlib.util as _util
import sys as _sys

# Every array urplan returns is numpy's; numpy itself loads with the first array (a fast import),
# but an interpreter without it is told so now, not at the first array.
if _util.find_spec("numpy") is None:  # pragma: no cover - depends on the interpreter
    raise ImportError(
        "urplan needs numpy, which %s cannot find. For Debian's python3: sudo apt-get install "
        "python3-numpy; for another interpreter: %s -m pip install numpy"
        % (_sys.executable, _sys.executable))

from . import data  # noqa: F401,E402  (the shipped example models)
from ._urplan import (  # noqa: F401,E402  (re-exported)
    ArgumentTypeError,
    CheckResult,
    ControllerError,
    Error,
    InputError,
    MissingFileError,
    NotVerified,
    Problem,
    RenderError,
    Scene,
    Task,
    TaskResult,
    Trajectory,
    arm_status,
    export_urscript,
    have_render,
    load_problem,
    load_trajectory,
    plan,
    plan_many,
    plan_task,
    planner_settings,
    planners,
    send,
    verify,
)

__all__ = [
    "ArgumentTypeError",
    "CheckResult",
    "ControllerError",
    "Error",
    "InputError",
    "MissingFileError",
    "NotVerified",
    "Problem",
    "RenderError",
    "Scene",
    "Task",
    "TaskResult",
    "Trajectory",
    "arm_status",
    "export_urscript",
    "have_render",
    "load_problem",
    "load_trajectory",
    "plan",
    "plan_many",
    "plan_task",
    "planner_settings",
    "planners",
    "send",
    "verify",
]

# Built with URPLAN_RENDER (EGL, OpenGL, libpng): pictures of scenes and trajectories.
if have_render:
    from ._urplan import Renderer, encode_png, render, write_png  # noqa: F401

    __all__ += ["Renderer", "encode_png", "render", "write_png"]

from ._urplan import __version__  # noqa: E402  (the one version, CMakeLists.txt)
