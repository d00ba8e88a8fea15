"""Round trips: render a known scene, register it, compare with the truth (and reshape on it)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.errors import InputError  # noqa: E402
from gelato.perception import (  # noqa: E402
    CleaningConfig,
    RegistrationConfig,
    compare_scenes,
    register_views,
    save_views,
)
from gelato.perception.views import View  # noqa: E402
from gelato.scene import Scene, load_scene  # noqa: E402


@pytest.fixture(scope="module")
def with_masks(views: list[View]):  # type: ignore[no-untyped-def]
    return register_views(views)


@pytest.fixture(scope="module")
def automatic(views: list[View]):  # type: ignore[no-untyped-def]
    return register_views(views, RegistrationConfig(use_masks=False))


def _check_accuracy(truth: Scene, estimate: Scene) -> None:
    cmp = compare_scenes(truth, estimate)
    assert cmp.recall == 1.0 and cmp.precision == 1.0, (cmp.missed, cmp.spurious)
    for m in cmp.matches:
        assert m.shape_correct, m
        assert m.center_error_m < 0.004 and m.size_error_m < 0.005, m
        assert not m.orientation_error_deg > 3.0, m  # NaN (sphere) passes


def test_masks_round_trip_names_shapes_and_poses(scene: Scene, with_masks) -> None:  # type: ignore[no-untyped-def]
    assert with_masks.segmentation == "masks"
    assert set(with_masks.scene.names) == set(scene.names)
    _check_accuracy(scene, with_masks.scene)
    sources = {o.name: o.shape_source for o in with_masks.objects}
    assert sources["red bowl"] == "label" and sources["table"] == "support"
    assert with_masks.scene.object("red bowl").attributes["category"] == "bowl"


def test_automatic_round_trip_names_by_colour_and_shape(scene: Scene, automatic) -> None:  # type: ignore[no-untyped-def]
    assert automatic.segmentation == "automatic"
    assert set(automatic.scene.names) == {
        "table",
        "red cylinder",
        "blue cuboid",
        "orange sphere",
        "green cone",
    }
    _check_accuracy(scene, automatic.scene)


def test_the_table_is_the_support_plane(scene: Scene, with_masks) -> None:  # type: ignore[no-untyped-def]
    table = with_masks.scene.object("table").primitive
    top = table.pose.position[2] + table.size[2] / 2
    assert top == pytest.approx(0.74, abs=0.002)
    assert with_masks.support.normal[2] > 0.9999


def test_icp_is_reported_for_every_camera(with_masks) -> None:  # type: ignore[no-untyped-def]
    assert [a.camera for a in with_masks.alignment] == ["cam0", "cam1"]
    second = with_masks.alignment[1]
    assert second.fitness > 0.3 and second.translation_m < 0.003  # the calibration was exact
    assert set(with_masks.timings) == {"back-projection", "alignment", "segmentation", "fitting"}
    json.dumps(with_masks.to_dict())


def test_same_input_same_scene(views: list[View], with_masks) -> None:  # type: ignore[no-untyped-def]
    """Repeatable to 0.1 mm: the seeds are fixed, but Open3D's multi-threaded sums change the last bits,
    and the fits that follow carry the difference (up to 2e-5 seen when the machine was loaded)."""
    again = register_views(views)
    for a, b in zip(again.scene.objects, with_masks.scene.objects, strict=True):
        assert a.name == b.name and a.shape == b.shape
        np.testing.assert_allclose(a.primitive.pose.as_matrix(), b.primitive.pose.as_matrix(), atol=1e-4)
        for key, value in a.primitive.parameters().items():
            np.testing.assert_allclose(value, b.primitive.parameters()[key], atol=1e-4)


def test_paper_cleaning_values_still_register(scene: Scene, views: list[View]) -> None:
    result = register_views(views, RegistrationConfig(cleaning=CleaningConfig.paper()))
    cmp = compare_scenes(scene, result.scene)
    assert cmp.recall == 1.0 and all(m.center_error_m < 0.006 for m in cmp.matches)


def test_one_view_is_enough_for_a_rough_scene(scene: Scene, views: list[View]) -> None:
    result = register_views(views[:1])
    cmp = compare_scenes(scene, result.scene)
    assert cmp.recall >= 0.75 and all(m.center_error_m < 0.015 for m in cmp.matches)


def test_no_table_and_no_masks_is_a_clear_error(views: list[View]) -> None:
    floating = [
        View(v.camera, v.color, np.where(v.depth_m < 0.9, v.depth_m, 0).astype(np.float32), {}) for v in views
    ]  # keep only the nearest part of the table: a strip too small for a plane
    config = RegistrationConfig(
        use_masks=False, segmentation=replace(RegistrationConfig().segmentation, min_plane_points=10**6)
    )
    with pytest.raises(InputError, match="no support plane"):
        register_views(floating, config)


def test_reshaping_on_the_registered_scene_is_safe_in_the_true_scene(scene: Scene, with_masks) -> None:  # type: ignore[no-untyped-def]
    """A path pressed towards the registered bowl keeps its clearance to the true bowl (within 4 mm)."""
    engine = pytest.importorskip("gelato.engine")
    if not hasattr(engine, "reshape_once"):
        pytest.skip("the reshaping engine has no reshape_once yet")
    x = np.linspace(-0.4, 0.4, 60)
    path = np.column_stack([x, np.full_like(x, 0.42), np.full_like(x, 0.86), np.full_like(x, 0.2)])
    constraints = [
        {"type": "distance", "direction": "closer", "target": "red bowl", "intensity": 1.0},
        {"type": "cartesian", "direction": "down", "intensity": 1.0},
    ]
    result = engine.reshape_once(path, with_masks.scene, constraints)
    moved = np.asarray(result.trajectory)[:, :3]
    assert np.max(np.abs(moved - path[:, :3])) > 0.01  # the path did change
    t = np.linspace(0, 1, 20)[:, None, None]  # dense samples along every segment
    samples = (moved[:-1] * (1 - t) + moved[1:] * t).reshape(-1, 3)
    registered = with_masks.scene.signed_distances(samples).min()
    true = scene.signed_distances(samples).min()
    assert registered < 0.03, "the path should come close to the objects for this test to mean anything"
    assert abs(true - registered) < 0.004
    if result.safe:
        assert true > 0.0, f"the path enters a true object by {-true * 1000:.1f} mm"


def test_cli_render_then_register(scene: Scene, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from gelato.cli.main import main
    from gelato.scene import save_scene

    save_scene(scene, tmp_path / "scene.json")
    views_dir, out, report = tmp_path / "views", tmp_path / "registered.json", tmp_path / "report.json"
    with pytest.raises(SystemExit) as info:
        main(
            [
                "render",
                str(tmp_path / "scene.json"),
                "--cameras",
                "2",
                "--out",
                str(views_dir),
                "--masks",
                "--width",
                "320",
                "--height",
                "240",
                "--fx",
                "307.5",
                "--azimuth",
                "20",
            ]
        )
    assert info.value.code == 0
    assert (views_dir / "cameras.json").is_file() and (
        views_dir / "cam1" / "masks" / "red_bowl.png"
    ).is_file()
    with pytest.raises(SystemExit) as info:
        main(["register", str(views_dir), "--out", str(out), "--report", str(report)])
    assert info.value.code == 0
    printed = capsys.readouterr().out
    assert "ICP cam1" in printed and "red bowl" in printed
    _check_accuracy(scene, load_scene(out))
    assert json.loads(report.read_text())["segmentation"] == "masks"
    with pytest.raises(SystemExit) as info:
        main(["register", str(views_dir), "--out", str(out), "--no-masks", "--no-icp", "--paper-cleaning"])
    assert info.value.code == 0
    assert "green cone" in load_scene(out).names


def test_cli_render_bad_scene_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from gelato.cli.main import main

    (tmp_path / "empty.json").write_text('{"objects": []}')
    with pytest.raises(SystemExit) as info:
        main(["render", str(tmp_path / "empty.json"), "--out", str(tmp_path / "v")])
    assert info.value.code == 2 and "no objects" in capsys.readouterr().err


def test_saved_views_register_like_the_in_memory_ones(views: list[View], with_masks, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from gelato.perception import register_folder

    save_views(tmp_path, views)
    loaded = register_folder(tmp_path)
    for a, b in zip(loaded.scene.objects, with_masks.scene.objects, strict=True):
        assert a.name == b.name
        # depth is rounded to 1 mm on disk; the table's extent is where its noisy border happens to end
        assert np.linalg.norm(a.position - b.position) < (0.01 if a.name == "table" else 0.001)
