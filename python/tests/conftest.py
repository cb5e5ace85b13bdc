"""Shared fixtures: the repository, the urplan binary beside the module, the seed problem.

ctest sets PYTHONPATH (build/python), URPLAN_SOURCE_DIR and URPLAN_BINARY; run by hand, the
defaults are this checkout and its build/ folder.
"""

import json
import os
import pathlib
import subprocess

import pytest

import urplan

SOURCE_DIR = pathlib.Path(
    os.environ.get("URPLAN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("URPLAN_BINARY", SOURCE_DIR / "build" / "urplan"))
SEED_PROBLEM = SOURCE_DIR / "mjcf" / "problems" / "seed.json"
SEED_SCENE = SOURCE_DIR / "mjcf" / "scenes" / "seed_workspace.xml"


def run_cli(*args, check=True):
    """Runs the urplan binary; returns (exit status, stdout, stderr)."""
    # The timeout is a safety net against a hung process, never a verdict on speed.
    proc = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True,
                          timeout=1200)
    if check and proc.returncode not in (0, 1):
        raise AssertionError(f"urplan {args}: exit {proc.returncode}: {proc.stderr}")
    return proc.returncode, proc.stdout, proc.stderr


def cli_json(*args):
    status, out, err = run_cli(*args)
    return status, json.loads(out)


def cli_error(*args):
    """The message the command line prints for bad input, without its "urplan CMD: " prefix."""
    status, out, err = run_cli(*args, check=False)
    assert status == 2, (status, out, err)
    prefix = f"urplan {args[0]}: "
    start = err.rfind("\n" + prefix) + 1  # the last message (0: the first line)
    assert err.startswith(prefix, start), err
    return err[start + len(prefix):].rstrip("\n")


@pytest.fixture(scope="session")
def problem():
    return urplan.load_problem(SEED_PROBLEM)


@pytest.fixture(scope="session")
def scene(problem):
    return problem.scene


@pytest.fixture(scope="session")
def solved(problem):
    traj = urplan.plan(problem.scene, problem.start, problem.goal, seed=1, time_limit=900.0)
    assert traj.status == "solved", traj.message
    return traj
