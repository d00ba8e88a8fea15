"""Labels, the category lexicon, colour names and unique names."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.perception.naming import COLOR_RGB, SHAPE_LEXICON, color_name, parse_label, unique_names  # noqa: E402


@pytest.mark.parametrize(
    ("label", "name", "shape", "color"),
    [
        ("red_bowl", "red bowl", "cylinder", "red"),
        ("coffee-mug", "coffee mug", "cylinder", None),
        ("orange", "orange", "sphere", None),
        ("orange_ball", "orange ball", "sphere", "orange"),
        ("Books", "books", "cuboid", None),
        ("traffic cone 2", "traffic cone 2", "cone", None),
        ("gray thing", "gray thing", None, "grey"),
        ("table", "table", None, None),
    ],
)
def test_parse_label(label: str, name: str, shape: str | None, color: str | None) -> None:
    parsed = parse_label(label)
    assert (parsed.name, parsed.shape, parsed.color) == (name, shape, color)


def test_support_words() -> None:
    assert parse_label("dining_table").support and not parse_label("cup").support


def test_lexicon_maps_only_to_fittable_shapes() -> None:
    assert set(SHAPE_LEXICON.values()) <= {"sphere", "cylinder", "cone", "cuboid", "capsule"}
    for word, shape in {
        "bowl": "cylinder",
        "cup": "cylinder",
        "mug": "cylinder",
        "can": "cylinder",
        "ball": "sphere",
        "orange": "sphere",
        "apple": "sphere",
        "book": "cuboid",
        "box": "cuboid",
        "cone": "cone",
    }.items():
        assert SHAPE_LEXICON[word] == shape


@pytest.mark.parametrize("name", sorted(COLOR_RGB))
def test_rendered_palette_colours_are_named_back_under_shading(name: str) -> None:
    rng = np.random.default_rng(0)
    shade = rng.uniform(0.4, 1.0, size=(400, 1))  # the renderer's ambient..full light
    rgb = np.clip(np.array(COLOR_RGB[name]) * shade + rng.normal(0, 2, (400, 3)), 0, 255)
    assert color_name(rgb) in ({name, "grey"} if name == "white" else {name})


def test_unique_names_keeps_order_and_first_names() -> None:
    names = ["red cylinder", "red cylinder", "blue box", "red cylinder", "red cylinder 2"]
    out = unique_names(names)
    assert len(set(out)) == len(out)
    assert out[0] == "red cylinder" and out[2] == "blue box" and out[4] == "red cylinder 2"
    assert all(o.startswith(n) for o, n in zip(out, names, strict=True))
