"""The views folder: round trips through PNG, and one clear sentence (exit 2) for every bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from PIL import Image  # noqa: E402

from gelato.cli.main import main  # noqa: E402
from gelato.errors import InputError  # noqa: E402
from gelato.perception.cameras import Camera  # noqa: E402
from gelato.perception.views import View, depth_units, load_views, save_views  # noqa: E402


def _view(rng: np.random.Generator, name: str = "cam0") -> View:
    cam = Camera.looking_at(name, [0.6, 0.0, 1.2], [0.0, 0.4, 0.7], width=32, height=24, fx=30.0)
    depth = rng.uniform(0.2, 3.0, size=(24, 32)).astype(np.float32)
    depth[rng.random(depth.shape) < 0.1] = 0.0
    color = rng.integers(0, 256, size=(24, 32, 3), dtype=np.uint8)
    masks = {"red_bowl": rng.random((24, 32)) < 0.3, "blue box": rng.random((24, 32)) < 0.2}
    return View(cam, color, depth, masks)


def test_round_trip_keeps_colour_masks_and_depth_to_one_unit(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    views = [_view(rng, "cam0"), _view(rng, "cam1")]
    save_views(tmp_path, views)
    loaded = load_views(tmp_path)
    for a, b in zip(views, loaded, strict=True):
        assert b.camera.name == a.camera.name
        np.testing.assert_allclose(b.camera.T_base_camera, a.camera.T_base_camera)
        assert np.array_equal(a.color, b.color)
        assert set(b.masks) == set(a.masks) and all(np.array_equal(a.masks[k], b.masks[k]) for k in a.masks)
        assert np.array_equal(b.depth_m == 0, a.depth_m == 0)
        assert np.max(np.abs(b.depth_m - a.depth_m)) <= 0.5 / a.camera.depth_scale + 1e-6
    assert load_views(tmp_path, masks=False)[0].masks == {}


def test_depth_png_is_16_bit_grey_and_exact(tmp_path: Path) -> None:
    """Every 16-bit value survives (no 8-bit truncation or byte swapping), big values included."""
    rng = np.random.default_rng(1)
    view = _view(rng)
    units = np.arange(24 * 32, dtype=np.int64).reshape(24, 32) * 85  # spans 0 .. 65195
    view = View(view.camera, view.color, (units / view.camera.depth_scale).astype(np.float32), {})
    save_views(tmp_path, [view])
    with Image.open(tmp_path / "cam0" / "depth.png") as img:
        assert img.mode == "I;16"
        assert np.array_equal(np.asarray(img).astype(np.int64), units)


def test_depth_units_clip_out_of_range_to_no_reading() -> None:
    out = depth_units(np.array([-1.0, 0.0, 1.2345, 70.0, np.nan]), 1000.0)
    assert out.dtype == np.dtype("<u2") and out.tolist() == [0, 0, 1234, 0, 0]


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    save_views(tmp_path, [_view(np.random.default_rng(2))])
    return tmp_path


def _expect_error(folder: Path, phrase: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(InputError, match=phrase):
        load_views(folder)
    with pytest.raises(SystemExit) as info:
        main(["register", str(folder), "--out", str(folder / "scene.json")])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1 and phrase.split()[0] in err


def test_missing_cameras_json(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (folder / "cameras.json").unlink()
    _expect_error(folder, "no cameras.json", capsys)


def test_missing_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _expect_error(tmp_path / "nowhere", "no such folder", capsys)


def test_missing_camera_folder(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cams = json.loads((folder / "cameras.json").read_text())
    cams.append({**cams[0], "name": "cam9"})
    (folder / "cameras.json").write_text(json.dumps(cams))
    _expect_error(folder, "missing folder of camera 'cam9'", capsys)


def test_wrong_image_size(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    Image.fromarray(np.zeros((10, 12), dtype=np.uint16)).save(folder / "cam0" / "depth.png")
    _expect_error(folder, "image is 12x10 pixels but camera 'cam0'", capsys)


def test_eight_bit_depth(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    Image.fromarray(np.zeros((24, 32), dtype=np.uint8)).save(folder / "cam0" / "depth.png")
    _expect_error(folder, "depth must be a 16-bit single-channel PNG", capsys)


def test_rgb_depth(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    Image.fromarray(np.zeros((24, 32, 3), dtype=np.uint8)).save(folder / "cam0" / "depth.png")
    _expect_error(folder, "got a 8-bit RGB image", capsys)


def test_grey_colour_image(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    Image.fromarray(np.zeros((24, 32), dtype=np.uint8)).save(folder / "cam0" / "color.png")
    _expect_error(folder, "colour must be an 8-bit RGB PNG", capsys)


def test_not_a_png(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (folder / "cam0" / "depth.png").write_bytes(b"this is not an image")
    _expect_error(folder, "not a PNG file", capsys)


def test_wrong_mask_size(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    Image.fromarray(np.zeros((5, 5), dtype=np.uint8)).save(folder / "cam0" / "masks" / "cup.png")
    _expect_error(folder, "image is 5x5 pixels", capsys)


@pytest.mark.parametrize(
    ("content", "phrase"),
    [
        ("[]", "non-empty list of cameras"),
        ("{not json", "malformed JSON"),
        ('[{"name": "cam0"}]', "lacks width"),
        (
            '[{"name": "cam0", "width": 32, "height": 24, "fx": 30, "fy": 30, "cx": 15.5, "cy": 11.5, '
            '"T_base_camera": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}]',
            "4x4",
        ),
        (
            '[{"name": "cam0", "width": 32, "height": 24, "fx": 30, "fy": 30, "cx": 15.5, "cy": 11.5, '
            '"T_base_camera": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]',
            "rigid transform",
        ),
    ],
)
def test_bad_cameras_json(
    folder: Path, content: str, phrase: str, capsys: pytest.CaptureFixture[str]
) -> None:
    (folder / "cameras.json").write_text(content)
    _expect_error(folder, phrase, capsys)


def test_duplicate_camera_names(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cams = json.loads((folder / "cameras.json").read_text())
    (folder / "cameras.json").write_text(json.dumps(cams + cams))
    _expect_error(folder, "camera names must be unique", capsys)


def test_views_without_any_depth_reading(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    Image.fromarray(np.zeros((24, 32), dtype=np.uint16)).save(folder / "cam0" / "depth.png")
    with pytest.raises(SystemExit) as info:
        main(["register", str(folder), "--out", str(folder / "scene.json")])
    assert info.value.code == 2
    assert "no view has a depth reading" in capsys.readouterr().err
