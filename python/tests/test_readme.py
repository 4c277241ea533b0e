"""The README's Python snippet runs as written, on a plan at the path it names."""

import contextlib
import io
import os
import re

from conftest import REPO, run_nudge


def readme_snippet():
    text = (REPO / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "the README has a Python snippet"
    return blocks[0]


def test_the_readme_snippet_runs_as_written(work):
    # The snippet reads out/slalom.plan.json (the main job's plan); a plan of hand-given pushes
    # of the same scene, with physics overrides, stands in for it here.
    (work / "out").mkdir()
    run_nudge(work, "simulate", "scenes/slalom.xml", "--action", "0.3,0.1,0,1", "--action", "0,0,0.5,0.4",
              "--object-friction", "box=0.3", "--cone", "elliptic", "--out", "out/slalom.plan.json")
    code = readme_snippet()
    assert 'nudge.load_plan("out/slalom.plan.json")' in code
    out = io.StringIO()
    cwd = os.getcwd()
    try:
        os.chdir(work)
        with contextlib.redirect_stdout(out):
            exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    text = out.getvalue()
    assert "hand-given none 2 actions" in text, text
    assert "largest deviation 0.0" in text, text
    assert "-1 start {}" in text and ("0 transit" in text or "0 transfer" in text), text
