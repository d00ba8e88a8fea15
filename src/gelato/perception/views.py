"""The multi-view RGB-D folder of ``shared/contracts.md``: reading, checking and writing it.

::

    VIEWS_DIR/
      cameras.json         [{"name", "width", "height", "fx", "fy", "cx", "cy", "T_base_camera",
                             "depth_scale"}]
      <name>/color.png     8-bit RGB, H x W
      <name>/depth.png     16-bit grey, depth along the optical axis in 1/depth_scale m (0 = no reading)
      <name>/masks/*.png   optional binary masks, one per object; the file stem is its label

Every problem is reported as one :class:`~gelato.errors.InputError` sentence naming the file.
"""

from __future__ import annotations

import os
import struct
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato._jsonio import read_json, write_json
from gelato.errors import InputError
from gelato.perception._deps import require
from gelato.perception.cameras import Camera

__all__ = ["CAMERAS_FILE", "View", "load_cameras", "load_views", "save_views"]

CAMERAS_FILE = "cameras.json"
_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: PNG colour types (IHDR byte 25) -> description, for error messages.
_PNG_COLOUR_TYPES = {0: "grey", 2: "RGB", 3: "palette", 4: "grey + alpha", 6: "RGBA"}


@dataclass(frozen=True)
class View:
    """One camera's images.

    Attributes:
        camera: its calibration.
        color: ``(H, W, 3)`` uint8 RGB.
        depth_m: ``(H, W)`` float32 depth along the optical axis, metres; 0 = no reading.
        masks: label -> ``(H, W)`` bool mask of one object (empty when segmentation is automatic).
    """

    camera: Camera
    color: NDArray[np.uint8]
    depth_m: NDArray[np.float32]
    masks: Mapping[str, NDArray[np.bool_]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        h, w = self.camera.shape
        name = self.camera.name
        if self.color.shape != (h, w, 3):
            raise InputError(f"camera {name!r}: colour image is {self.color.shape}, expected ({h}, {w}, 3)")
        if self.depth_m.shape != (h, w):
            raise InputError(f"camera {name!r}: depth image is {self.depth_m.shape}, expected ({h}, {w})")
        for label, mask in self.masks.items():
            if mask.shape != (h, w):
                raise InputError(f"camera {name!r}: mask {label!r} is {mask.shape}, expected ({h}, {w})")


# -- PNG helpers --------------------------------------------------------------------------------------
def _png_header(path: Path) -> tuple[int, int, int, int]:
    """``(width, height, bit depth, colour type)`` from a PNG's IHDR chunk."""
    try:
        with path.open("rb") as fh:
            head = fh.read(29)
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot be read ({exc.strerror})") from None
    if len(head) < 29 or not head.startswith(_PNG_SIGNATURE) or head[12:16] != b"IHDR":
        raise InputError(f"{path}: not a PNG file")
    width, height, bit_depth, colour_type = struct.unpack(">IIBB", head[16:26])
    return width, height, bit_depth, colour_type


def _read_png(path: Path) -> NDArray[Any]:
    image_module = require("PIL.Image", "reading RGB-D images")
    try:
        with image_module.open(path) as img:
            img.load()
            if img.mode == "P":
                img = img.convert("RGB")
            return np.array(img)
    except OSError as exc:
        raise InputError(f"{path}: cannot be decoded as PNG ({exc})") from None


def _check_size(path: Path, width: int, height: int, camera: Camera) -> None:
    if (width, height) != (camera.width, camera.height):
        raise InputError(
            f"{path}: image is {width}x{height} pixels but camera {camera.name!r} in {CAMERAS_FILE} says "
            f"{camera.width}x{camera.height}"
        )


def read_depth_png(path: Path, camera: Camera) -> NDArray[np.float32]:
    """A 16-bit single-channel depth PNG as metres ``(H, W)`` float32 (0 = no reading)."""
    width, height, bit_depth, colour_type = _png_header(path)
    if bit_depth != 16 or colour_type != 0:
        kind = f"{bit_depth}-bit {_PNG_COLOUR_TYPES.get(colour_type, 'unknown')}"
        raise InputError(
            f"{path}: depth must be a 16-bit single-channel PNG in 1/depth_scale m, got a {kind} image"
        )
    _check_size(path, width, height, camera)
    raw = _read_png(path)
    return (raw.astype(np.float32) / np.float32(camera.depth_scale)).astype(np.float32)


def read_color_png(path: Path, camera: Camera) -> NDArray[np.uint8]:
    """An 8-bit RGB (or RGBA, alpha dropped) PNG as ``(H, W, 3)`` uint8."""
    width, height, bit_depth, colour_type = _png_header(path)
    if bit_depth != 8 or colour_type not in (2, 3, 6):
        kind = f"{bit_depth}-bit {_PNG_COLOUR_TYPES.get(colour_type, 'unknown')}"
        raise InputError(f"{path}: colour must be an 8-bit RGB PNG, got a {kind} image")
    _check_size(path, width, height, camera)
    return np.ascontiguousarray(_read_png(path)[..., :3], dtype=np.uint8)


def read_mask_png(path: Path, camera: Camera) -> NDArray[np.bool_]:
    """A mask PNG (any bit depth; non-zero = inside) as ``(H, W)`` bool."""
    width, height, _, _ = _png_header(path)
    _check_size(path, width, height, camera)
    raw = _read_png(path)
    return np.asarray(raw.any(axis=-1) if raw.ndim == 3 else raw != 0, dtype=bool)


def _write_png(path: Path, array: NDArray[Any]) -> None:
    image_module = require("PIL.Image", "writing RGB-D images")
    path.parent.mkdir(parents=True, exist_ok=True)
    image_module.fromarray(array).save(path)


# -- the folder -----------------------------------------------------------------------------------
def load_cameras(path: str | os.PathLike[str]) -> list[Camera]:
    """The cameras of a ``cameras.json`` file (a list, or ``{"cameras": [...]}``)."""
    data = read_json(path)
    if isinstance(data, Mapping) and "cameras" in data:
        data = data["cameras"]
    if not isinstance(data, list) or not data:
        raise InputError(f"{path}: must hold a non-empty list of cameras")
    try:
        cameras = [Camera.from_dict(raw, i) for i, raw in enumerate(data)]
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None
    names = [c.name for c in cameras]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise InputError(f"{path}: camera names must be unique; repeated: {', '.join(duplicates)}")
    return cameras


def load_views(folder: str | os.PathLike[str], *, masks: bool = True) -> list[View]:
    """Read a views folder; with ``masks=False`` any ``masks/`` sub-folders are ignored."""
    root = Path(folder)
    if not root.is_dir():
        raise InputError(f"{root}: no such folder (expected a views folder with {CAMERAS_FILE})")
    if not (root / CAMERAS_FILE).is_file():
        raise InputError(f"{root}: no {CAMERAS_FILE}; a views folder needs one (see docs/perception.md)")
    views = []
    for camera in load_cameras(root / CAMERAS_FILE):
        cam_dir = root / camera.name
        if not cam_dir.is_dir():
            raise InputError(f"{cam_dir}: missing folder of camera {camera.name!r} listed in {CAMERAS_FILE}")
        color = read_color_png(cam_dir / "color.png", camera)
        depth_m = read_depth_png(cam_dir / "depth.png", camera)
        view_masks: dict[str, NDArray[np.bool_]] = {}
        if masks and (cam_dir / "masks").is_dir():
            for mask_path in sorted((cam_dir / "masks").glob("*.png")):
                view_masks[mask_path.stem] = read_mask_png(mask_path, camera)
        views.append(View(camera, color, depth_m, view_masks))
    return views


def depth_units(depth_m: NDArray[np.floating[Any]], depth_scale: float) -> NDArray[np.uint16]:
    """Metres -> 16-bit depth units (rounded; readings beyond 65535 units become 0 = no reading)."""
    units = np.rint(np.nan_to_num(np.asarray(depth_m, dtype=np.float64), nan=0.0) * depth_scale)
    units[(units < 0) | (units > np.iinfo(np.uint16).max)] = 0
    return units.astype("<u2")


def save_views(folder: str | os.PathLike[str], views: list[View]) -> None:
    """Write views in the folder format; stale ``masks/*.png`` of these cameras are removed first."""
    root = Path(folder)
    root.mkdir(parents=True, exist_ok=True)
    for view in views:
        cam_dir = root / view.camera.name
        _write_png(cam_dir / "color.png", np.ascontiguousarray(view.color, dtype=np.uint8))
        _write_png(cam_dir / "depth.png", depth_units(view.depth_m, view.camera.depth_scale))
        mask_dir = cam_dir / "masks"
        if mask_dir.is_dir():
            for old in mask_dir.glob("*.png"):
                old.unlink()
        for label, mask in view.masks.items():
            _write_png(mask_dir / f"{label}.png", np.where(mask, 255, 0).astype(np.uint8))
    write_json(root / CAMERAS_FILE, [v.camera.to_dict() for v in views])
