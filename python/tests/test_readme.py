"""The README's Python example, run as written in a scratch folder (its models from urplan.data)."""

import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def readme_blocks():
    text = (SOURCE_DIR / "README.md").read_text()
    section = text[text.index("\n## Python\n"):]
    section = section[:section.index("\n## ", 1)]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def readme_example():
    return readme_blocks()[0]


def test_readme_example_runs(tmp_path):
    code = readme_example()
    assert 8 <= len(code.strip().splitlines()) <= 12
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                          text=True, timeout=1200, env=os.environ)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("CheckResult(valid=True")
    assert lines[1].startswith("solved (")
    assert lines[2] == "True"
    script = (tmp_path / "seed.script").read_text()
    assert script.startswith("def urplan_program():") and "movej(" in script
    assert (tmp_path / "seed.png").read_bytes().startswith(b"\x89PNG")


def test_readme_batch_example_runs(tmp_path):
    blocks = readme_blocks()
    assert len(blocks) == 2
    # The batch block continues the example (its scene and problem), without the rendering.
    setup = "\n".join(line for line in blocks[0].splitlines() if "render" not in line)
    proc = subprocess.run([sys.executable, "-c", setup + "\n" + blocks[1] + "\nprint(len(trajs))"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=1200,
                          env=os.environ)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    fraction, shape = lines[3].split(" ", 1)
    assert 0.0 < float(fraction) < 1.0 and shape == "(1000, 6)"
    assert lines[4] == "4"
