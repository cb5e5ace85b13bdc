"""A notebook's worth of urplan, as a script: a scene built in code (the seed workspace and two
boxes), 100 problems planned in one batch on two threads with a status per row, a framed
picture of one plan, and its program exported (verified). Runs from any folder after
``pip install`` (its models come with the package); writes into the folder given (default:
the current one).

    python3 notebook.py [OUT_DIR]
"""

import pathlib
import sys
from typing import Dict, List

import numpy as np

import urplan


def main(out: pathlib.Path) -> int:
    problem = urplan.load_problem(urplan.data.path("seed.json"))
    # Two boxes beside the seed's workspace, in code: a new scene, the seed's unchanged.
    scene = problem.scene.add_box([0.45, 0.45, 0.05], [0.05, 0.05, 0.05], name="crate_a")
    scene = scene.add_box([-0.45, 0.45, 0.05], [0.05, 0.05, 0.05], name="crate_b")
    print("obstacles:", [o["name"] for o in scene.obstacles][-2:])
    # 100 problems: the seed's start to goals spread about its goal, some of them invalid.
    rng = np.random.default_rng(0)
    goal = problem.goal
    assert goal is not None  # the seed's goal is joints, not a pose
    goals = goal + rng.normal(0.0, 0.8, size=(100, 6))
    starts = np.repeat(problem.start[None, :], 100, axis=0)
    done: List[int] = []
    trajs = urplan.plan_many(scene, starts, goals, threads=2, time_limit=5.0,
                             progress=lambda n, total: done.append(n))
    statuses: Dict[str, int] = {}
    for t in trajs:
        statuses[t.status] = statuses.get(t.status, 0) + 1
    print("statuses:", dict(sorted(statuses.items())))
    solved = [t for t in trajs if t.status == "solved"]
    if not solved:
        print("no row was solved", file=sys.stderr)
        return 1
    first = solved[0]
    if urplan.have_render:
        image = urplan.render(scene, first, width=480, height=360)
        urplan.write_png(str(out / "notebook.png"), image)
        print("picture:", out / "notebook.png", image.shape)
    program = urplan.export_urscript(scene, first, one_way=True)
    (out / "notebook.script").write_text(program)
    print("program:", out / "notebook.script", len(program.splitlines()), "lines")
    return 0


if __name__ == "__main__":
    folder = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    folder.mkdir(parents=True, exist_ok=True)
    sys.exit(main(folder))
