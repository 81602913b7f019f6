"""prism.explain_point returns what `prism explain --point ... --json` prints."""

import json
import subprocess

import numpy as np

import prism


def cli_json(cli, *args):
    return json.loads(subprocess.run([cli, "explain", *args, "--json"], check=True, capture_output=True, text=True).stdout)


def test_explain_point_equals_the_clis_json(cli):
    assert prism.explain_point((1, 2, 3)) == cli_json(cli, "--point", "1,2,3")
    got = prism.explain_point((0.5, -1, 2), model="translate(1,0,0) rotate(30,0,1,0) scale(2)", eye=(1, 2, 6),
                              target=(0, 0.5, 0), fovy=60, near=0.5, far=50, width=320, height=200)
    want = cli_json(cli, "--point", "0.5,-1,2", "--model", "translate(1,0,0) rotate(30,0,1,0) scale(2)",
                    "--eye", "1,2,6", "--target", "0,0.5,0", "--fovy", "60", "--near", "0.5", "--far", "50",
                    "--width", "320", "--height", "200")
    assert got == want
    clipped = prism.explain_point((0, 0, -200), ortho=2)
    assert clipped == cli_json(cli, "--point", "0,0,-200", "--ortho", "2")
    assert clipped["clipped"] and clipped["clip_reasons"]


def test_explain_point_takes_a_matrix_for_the_model():
    m = np.eye(4)
    m[:3, 3] = (1, 0, 0)
    a = prism.explain_point((1, 2, 3), model=m)
    b = prism.explain_point((1, 2, 3), model="translate(1,0,0)")
    assert a["matrices"] == b["matrices"] and a["point"] == b["point"] and a["point"]["world"] == [2, 2, 3, 1]
    # A matrix has no calls to list; the text has one.
    assert a["model_factors"] == [] and b["model_factors"][0]["call"] == "translate(1,0,0)"
