"""3-D frames rendered by MuJoCo offscreen: not blank, and they change as the plan runs."""

import numpy as np
import pytest

import nudge
from nudge import video
from conftest import run_nudge


def test_rendered_frames_are_not_blank_and_differ(work, tmp_path):
    run_nudge(work, "simulate", "scenes/push_one.xml", "--action", "0.3,0,0,1", "--action", "0,0.3,0,0.5", "--out", "plan.json")
    plan = nudge.load_plan(work / "plan.json")
    frames = video.render_frames(plan, width=160, height=120, frame_every=200, max_frames=4)
    assert len(frames) == 4
    for f in frames:
        assert f.shape == (120, 160, 3) and f.dtype == np.uint8
        assert f.std() > 10, "a blank frame"
        assert len(np.unique(f.reshape(-1, 3), axis=0)) > 50, "a frame of a few flat colours"
    changes = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames, frames[1:])]
    assert all(c > 0.05 for c in changes), changes
    out = tmp_path / "plan.gif"
    video.write_gif(frames, out, fps=10)
    assert out.read_bytes()[:6] == b"GIF89a"
    with pytest.raises(ValueError, match=r"\.gif"):
        video.write_video(plan, tmp_path / "plan.mp4")
