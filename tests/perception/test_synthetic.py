"""Random tabletop scenes and camera rigs."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.geometry.mesh import tessellate  # noqa: E402
from gelato.perception.synthetic import TabletopConfig, camera_rig, random_tabletop_scene  # noqa: E402
from gelato.scene import Scene  # noqa: E402


@pytest.mark.parametrize("seed", range(8))
def test_objects_rest_on_the_table_apart_and_named_by_colour_and_shape(seed: int) -> None:
    cfg = TabletopConfig()
    scene = random_tabletop_scene(np.random.default_rng(seed), cfg)
    table, *objects = scene.objects
    assert table.name == "table" and cfg.n_objects[0] <= len(objects) <= cfg.n_objects[1]
    top = cfg.table_center_m[2]
    for obj in objects:
        vertices, _ = tessellate(obj.primitive, 64)  # the lowest point touches the table top
        assert vertices[:, 2].min() == pytest.approx(top, abs=1e-3)
        assert obj.name == f"{obj.attributes['color']} {obj.shape}"
    colors = [o.attributes["color"] for o in objects]
    assert len(set(colors)) == len(colors)
    for i, a in enumerate(objects):
        for b in objects[i + 1 :]:
            assert np.hypot(*(a.position - b.position)[:2]) > cfg.min_gap_m


def test_same_seed_same_scene() -> None:
    a = random_tabletop_scene(np.random.default_rng(3))
    b = random_tabletop_scene(np.random.default_rng(3))
    assert [o.primitive for o in a.objects] == [o.primitive for o in b.objects]


def test_camera_rig_circles_the_objects_and_looks_at_them(scene: Scene) -> None:
    cams = camera_rig(scene, 4, distance_m=0.9, elevation_deg=40.0)
    centroid = np.mean([o.position for o in scene.objects if o.name != "table"], axis=0)
    for cam in cams:
        offset = cam.position_base - centroid
        assert np.linalg.norm(offset) >= 0.9 - 1e-9
        assert np.degrees(np.arcsin(offset[2] / np.linalg.norm(offset))) == pytest.approx(40.0)
        uv, _ = cam.project(centroid[None])
        np.testing.assert_allclose(uv[0], [cam.cx, cam.cy], atol=1e-6)
    azimuths = sorted(
        np.degrees(np.arctan2(c.position_base[1] - centroid[1], c.position_base[0] - centroid[0])) % 360
        for c in cams
    )
    np.testing.assert_allclose(np.diff(azimuths), 90.0, atol=1e-6)
    assert [c.name for c in cams] == ["cam0", "cam1", "cam2", "cam3"]


def test_no_cameras_is_an_error(scene: Scene) -> None:
    from gelato.errors import InputError

    with pytest.raises(InputError, match="at least 1"):
        camera_rig(scene, 0)
