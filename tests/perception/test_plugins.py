"""Plug-ins are off by default; asked for without weights or endpoints they say what is missing."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.errors import GelatoError, InputError  # noqa: E402
from gelato.perception import register_views  # noqa: E402
from gelato.perception._deps import DependencyError, require  # noqa: E402
from gelato.perception.clouds import Cloud  # noqa: E402
from gelato.perception.plugins import GroundedSamMasks, Suggestion, VlmNamer, _parse_suggestion  # noqa: E402
from gelato.perception.views import View  # noqa: E402


def test_missing_weights_folder(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="Grounding-DINO weights not found"):
        GroundedSamMasks(tmp_path / "dino", tmp_path / "sam", ["cup"])


def test_missing_vlm_endpoint(monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("openai")
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.delenv("OPENAI_BASE_URL", raising=False)
    with pytest.raises(InputError, match="VLM naming needs an endpoint"):
        VlmNamer("gpt-4o")


def test_missing_package_names_the_extra() -> None:
    with pytest.raises(DependencyError, match=r"pip install 'gelato\[perception\]'"):
        require("no_such_module_for_gelato", "testing")
    assert issubclass(DependencyError, GelatoError)


def test_cli_segmenter_without_weights_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from gelato.cli.main import main

    with pytest.raises(SystemExit) as info:
        main(["register", str(tmp_path), "--out", str(tmp_path / "s.json"), "--segmenter", "grounded-sam"])
    assert info.value.code == 2 and "needs --dino PATH" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ('{"name": "coffee mug", "shape": "cylinder"}', Suggestion("coffee mug", "cylinder")),
        ('Sure! ```json\n{"name": "ball", "shape": "Sphere"}\n```', Suggestion("ball", "sphere")),
        ('{"name": "box", "shape": "book"}', Suggestion("box", "cuboid")),  # a category word is mapped
        ('{"name": "thing", "shape": "torus"}', Suggestion("thing", None)),
        ("no json here", None),
    ],
)
def test_vlm_answers_are_parsed_leniently(text: str, expected: Suggestion | None) -> None:
    assert _parse_suggestion(text) == expected


class _FakeMasks:
    """A mask provider that finds nothing: an empty "red_mug" mask in every view."""

    def masks(self, view: View) -> dict[str, np.ndarray]:
        h, w = view.depth_m.shape
        mask = np.zeros((h, w), dtype=bool)
        return {"red_mug": mask}


class _FakeNamer:
    def name(self, cloud: Cloud, color: str) -> Suggestion | None:
        return Suggestion(f"{color} thing", "cuboid")


def test_plugins_plug_into_registration(views: list[View]) -> None:
    bare = [View(v.camera, v.color, v.depth_m, {}) for v in views]
    named = register_views(bare, namer=_FakeNamer())
    assert all(o.shape == "cuboid" for o in named.scene.objects)
    assert {o.shape_source for o in named.objects} == {"support", "plugin"}
    assert any(n.endswith("thing") for n in named.scene.names)
    # an (empty) mask from a provider switches registration to masks: nothing is labelled, only the table
    masked = register_views(bare, mask_provider=_FakeMasks())
    assert masked.segmentation == "masks" and masked.scene.names == ["table"]


def test_without_open3d_register_says_how_to_install_it(
    views: list[View], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import sys

    from gelato.cli.main import main
    from gelato.perception import save_views

    save_views(tmp_path, views)
    monkeypatch.setitem(sys.modules, "open3d", None)  # makes `import open3d` fail
    with pytest.raises(SystemExit) as info:
        main(["register", str(tmp_path), "--out", str(tmp_path / "scene.json")])
    err = capsys.readouterr().err
    assert info.value.code == 2 and "pip install 'gelato[perception]'" in err and "Traceback" not in err
