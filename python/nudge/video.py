"""3-D videos of a plan, rendered by MuJoCo's own renderer offscreen (EGL when there is no
display), from a re-simulation of the plan; a camera frames the scene's workspace.

    python -m nudge.video out/slalom.plan.json --out slalom_3d.gif
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import List, Optional

import mujoco
import numpy as np

from .physics import load_model, run_action, start_data
from .plan import Plan, PlanError, load_plan


def workspace_camera(model: mujoco.MjModel, data: mujoco.MjData, aspect: float, azimuth: float = 90.0, elevation: float = -45.0) -> mujoco.MjvCamera:
    """A free camera looking at the centre of the `workspace` site from `elevation` degrees
    above the table, far enough that the workspace rectangle fills the picture."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    s = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "workspace")
    if s >= 0:
        center = data.site_xpos[s].copy()
        half = model.site_size[s][:2]
    else:
        center = model.stat.center.copy()
        half = np.array([model.stat.extent, model.stat.extent]) / 2
    cam.lookat[:] = [center[0], center[1], 0.0]
    fovy = math.radians(model.vis.global_.fovy)
    # Seen from the camera, one extent of the workspace spans the picture's width, the other
    # (foreshortened by the elevation) its height; the larger need sets the distance.
    across, deep = (half[0], half[1]) if abs(math.sin(math.radians(azimuth))) > 0.5 else (half[1], half[0])
    need_w = across / (math.tan(fovy / 2) * aspect)
    need_h = deep * abs(math.sin(math.radians(elevation))) / math.tan(fovy / 2)
    cam.distance = 1.08 * max(need_w, need_h)
    cam.azimuth = azimuth
    cam.elevation = elevation
    return cam


def render_frames(plan: Plan, width: int = 480, height: int = 320, frame_every: int = 50, max_frames: Optional[int] = None, model: Optional[mujoco.MjModel] = None) -> List[np.ndarray]:
    """Re-simulates the plan and renders a frame (height x width x 3, uint8) at the start, every
    `frame_every` steps and at the end of every action; at most `max_frames` frames."""
    if frame_every < 1:
        raise ValueError("frame_every must be at least 1")
    model = model if model is not None else load_model(plan)
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    data = start_data(model, plan)
    renderer = mujoco.Renderer(model, height, width)
    try:
        cam = workspace_camera(model, data, width / height)
        frames: List[np.ndarray] = []
        count = [0]

        def grab(d):
            if max_frames is None or len(frames) < max_frames:
                renderer.update_scene(d, camera=cam)
                frames.append(renderer.render().copy())

        def step(d):
            count[0] += 1
            if count[0] % frame_every == 0:
                grab(d)

        grab(data)
        for a in plan.actions:
            if max_frames is not None and len(frames) >= max_frames:
                break
            run_action(model, data, a.ctrl, a.push_steps, a.settle_steps, on_step=step)
        mujoco.mj_forward(model, data)
        grab(data)
        return frames
    finally:
        renderer.close()


def write_gif(frames: List[np.ndarray], out, fps: int = 20) -> None:
    """Writes frames as an animated GIF (Pillow), looping."""
    from PIL import Image

    if not frames:
        raise ValueError("no frames to write")
    images = [Image.fromarray(f).quantize(colors=128, method=Image.Quantize.MEDIANCUT) for f in frames]
    images[0].save(out, save_all=True, append_images=images[1:], duration=max(1, round(1000 / fps)), loop=0, optimize=True)


def write_video(plan: Plan, out, width: int = 480, height: int = 320, frame_every: int = 50, fps: int = 20) -> int:
    """Renders the plan in 3-D into `out` (.gif); returns the number of frames."""
    out = Path(out)
    if out.suffix.lower() != ".gif":
        raise ValueError(f"{out}: a 3-D video is written as an animated GIF; give a file name ending in .gif")
    frames = render_frames(plan, width, height, frame_every)
    write_gif(frames, out, fps)
    return len(frames)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m nudge.video", description="Render a nudge plan in 3-D (MuJoCo's renderer, offscreen) as an animated GIF.")
    p.add_argument("plan", help="the plan file (nudge-plan/1)")
    p.add_argument("--out", required=True, help="the animation (.gif)")
    p.add_argument("--width", type=int, default=480)
    p.add_argument("--height", type=int, default=320)
    p.add_argument("--frame-every", type=int, default=50, help="a frame every N simulation steps")
    p.add_argument("--fps", type=int, default=20)
    a = p.parse_args(argv)
    try:
        n = write_video(load_plan(a.plan), a.out, a.width, a.height, a.frame_every, a.fps)
    except (PlanError, ValueError) as e:
        print(f"nudge.video: error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {a.out} ({n} frames)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
