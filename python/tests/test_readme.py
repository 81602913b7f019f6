"""The ten-line examples newcomers copy (README.md, "Use it from Python"; docs/PYTHON.md, "Ten
lines") run as they are written and print what their comments say, so they cannot go stale."""

import os
import re
import subprocess
import sys

import pytest

import prism
from conftest import ROOT


def python_block(doc, heading):
    text = (ROOT / doc).read_text()
    section = text[text.index(heading):]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    assert match, f"{doc}: no python block under {heading!r}"
    return match.group(1)


@pytest.mark.parametrize("doc,heading", [("README.md", "## Use it from Python"), ("docs/PYTHON.md", "## Ten lines")])
def test_the_ten_line_example_runs(doc, heading, tmp_path):
    code = python_block(doc, heading)
    assert len([l for l in code.splitlines() if l.strip()]) <= 10, code
    # The package under test (the build tree's or an installed one), found from another folder.
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.path.dirname(os.path.dirname(prism.__file__)),
                                                        os.environ.get("PYTHONPATH", "")]))
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    # print(out.color.shape, out.depth[240, 320]): the array's shape and the plane's z.
    shape, depth = re.fullmatch(r"(\(480, 640, 3\)) (\S+)\n", p.stdout).groups()
    assert float(depth) == pytest.approx(4.0, abs=1e-5)
    png = (tmp_path / "triangle.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and png[16:24] == (640).to_bytes(4, "big") + (480).to_bytes(4, "big")
