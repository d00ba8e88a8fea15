"""A video of a simulation: MuJoCo's off-screen ``Renderer`` (EGL on Linux) and imageio-ffmpeg's ffmpeg.

Frames are drawn at ``t_k = k / fps`` for ``k = 0 … ⌊T·fps⌋`` (``T`` the simulated duration), each from
the simulated joints of the nearest step, with the commanded TCP path drawn as a green line and the
contacts of that configuration (MuJoCo's contact points) in red. The camera looks at the arm and its
path from the front left of the base. The MP4 is H.264, ``yuv420p`` (what browsers and players play),
written to a temporary file next to the target and renamed, so a failure never leaves half a video.
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Generator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.errors import GelatoError
from gelato.robot._deps import require
from gelato.robot.sim_model import SimModel, import_mujoco
from gelato.robot.simulate import SimResult

__all__ = ["RenderError", "VideoInfo", "frame_times", "render_frame", "write_video"]

Array = NDArray[np.float64]

#: the most line segments the commanded path is drawn with
_PATH_SEGMENTS = 200


class RenderError(GelatoError):
    """Off-screen rendering is not available here (no EGL, no OpenGL driver)."""


@dataclass(frozen=True)
class VideoInfo:
    """What was written: the file, its frame count and rate, and its size in pixels."""

    path: str
    frames: int
    fps: float
    width: int
    height: int

    def to_dict(self) -> dict[str, Any]:
        return {
            "path": self.path,
            "frames": self.frames,
            "fps": self.fps,
            "width": self.width,
            "height": self.height,
        }


def frame_times(duration_s: float, fps: float) -> Array:
    """``(F,)`` the frame times ``k / fps`` for ``k = 0 … ⌊duration·fps⌋``, seconds."""
    return np.arange(math.floor(duration_s * fps + 1e-9) + 1) / fps


def _renderer(mj: Any, model: Any, width: int, height: int) -> Any:
    """MuJoCo's off-screen renderer, or :class:`RenderError` in one sentence."""
    backend = os.environ.get("MUJOCO_GL", "default")
    try:
        renderer = mj.Renderer(model, height=height, width=width)
    except Exception as exc:
        reason = " ".join(str(exc).split()).rstrip(".") or type(exc).__name__
        raise RenderError(
            f"off-screen rendering failed (MUJOCO_GL={backend}: {reason}); gelato renders through EGL: "
            "install libegl1, libegl-mesa0, libgl1-mesa-dri and libopengl0 (scripts/setup-dev.sh does) "
            "and leave MUJOCO_GL unset or egl"
        ) from None
    return renderer


def _camera(mj: Any, sm: SimModel, path_scene: Array) -> Any:
    """A free camera on the arm and its path, from the front left of the base."""
    base = sm.robot.base
    up = base.position + base.R_world_local @ np.array([0.0, 0.0, 0.8])
    pts = np.vstack([path_scene, base.position[None], up[None]])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    forward = base.R_world_local[:, 0]
    camera = mj.MjvCamera()
    camera.type = mj.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = 0.5 * (lo + hi)
    camera.distance = 1.1 * float(np.linalg.norm(hi - lo)) + 0.4
    camera.azimuth = math.degrees(math.atan2(forward[1], forward[0])) + 180.0 + 40.0
    camera.elevation = -20.0
    return camera


def _draw_path(mj: Any, scene: Any, path_scene: Array) -> None:
    """Append the commanded TCP path to a ``MjvScene`` as green line segments."""
    for a, b in itertools.pairwise(path_scene):
        if scene.ngeom >= scene.maxgeom:
            return
        geom = scene.geoms[scene.ngeom]
        mj.mjv_initGeom(
            geom,
            mj.mjtGeom.mjGEOM_LINE,
            np.zeros(3),
            np.zeros(3),
            np.eye(3).ravel(),
            np.array([0.1, 0.8, 0.2, 1.0], dtype=np.float32),
        )
        mj.mjv_connector(geom, mj.mjtGeom.mjGEOM_LINE, 3.0, a, b)
        scene.ngeom += 1


def _frames(
    sm: SimModel, q_frames: Array, path_scene: Array, width: int, height: int
) -> Generator[NDArray[np.uint8], None, None]:
    mj = import_mujoco()
    model = sm.model
    frame = model.vis.global_  # the off-screen buffer must hold the frame (its size is read at start)
    frame.offwidth, frame.offheight = max(frame.offwidth, width), max(frame.offheight, height)
    renderer = _renderer(mj, model, width, height)
    try:
        data = mj.MjData(model)
        camera = _camera(mj, sm, path_scene)
        option = mj.MjvOption()
        option.flags[mj.mjtVisFlag.mjVIS_CONTACTPOINT] = True
        for q in q_frames:
            data.qpos[sm.qpos_adr] = q
            mj.mj_forward(model, data)
            renderer.update_scene(data, camera=camera, scene_option=option)
            _draw_path(mj, renderer.scene, path_scene)
            try:
                image = renderer.render().copy()
            except Exception as exc:
                raise RenderError(f"off-screen rendering failed while drawing a frame ({exc})") from None
            yield image
    finally:
        renderer.close()


def _path_scene(sm: SimModel, result: SimResult) -> Array:
    idx = np.unique(np.linspace(0, len(result.q_ref_rad) - 1, _PATH_SEGMENTS + 1).round().astype(int))
    p, _ = sm.robot.fk(result.q_ref_rad[idx])
    return p


def _q_at(result: SimResult, times_s: Array) -> Array:
    idx = np.clip(np.searchsorted(result.times_s, times_s - 1e-9), 0, len(result.times_s) - 1)
    return result.q_rad[idx]


def render_frame(
    sm: SimModel, result: SimResult, time_s: float, size: tuple[int, int] = (640, 480)
) -> NDArray[np.uint8]:
    """One frame ``(height, width, 3)`` of the simulation at ``time_s`` (the docs' picture)."""
    frames = _frames(sm, _q_at(result, np.array([time_s])), _path_scene(sm, result), *size)
    try:
        return next(frames)
    finally:
        frames.close()


def write_video(
    path: str | os.PathLike[str],
    sm: SimModel,
    result: SimResult,
    fps: float = 30.0,
    size: tuple[int, int] = (640, 480),
) -> VideoInfo:
    """Render the simulation and encode it as an MP4 at ``path``.

    Args:
        path: the ``.mp4`` file (its folder must exist).
        sm: the model the result was simulated on.
        result: :func:`gelato.robot.simulate.simulate`'s result.
        fps: frames per second.
        size: ``(width, height)`` pixels, multiples of 16 (what H.264's macro blocks want).

    Raises:
        RenderError: no off-screen rendering here (EGL missing or failing).
    """
    imageio_ffmpeg = require("imageio_ffmpeg", "writing the video")
    width, height = size
    target = Path(path)
    times = frame_times(result.duration_s, fps)
    frames = _frames(sm, _q_at(result, times), _path_scene(sm, result), width, height)
    first = next(frames)  # a renderer that cannot start fails here, before ffmpeg runs
    tmp = target.with_name(f".{target.stem}.{os.getpid()}.tmp{target.suffix or '.mp4'}")
    writer = imageio_ffmpeg.write_frames(
        str(tmp),
        (width, height),
        fps=fps,
        codec="libx264",
        pix_fmt_in="rgb24",
        pix_fmt_out="yuv420p",
        macro_block_size=16,
        ffmpeg_log_level="error",
        output_params=["-movflags", "+faststart"],
    )
    count = 0
    try:
        writer.send(None)
        writer.send(np.ascontiguousarray(first))
        count = 1
        for frame in frames:
            writer.send(np.ascontiguousarray(frame))
            count += 1
        writer.close()
        tmp.replace(target)
    except BaseException:
        frames.close()
        writer.close()
        tmp.unlink(missing_ok=True)
        raise
    return VideoInfo(str(target), count, float(fps), width, height)
