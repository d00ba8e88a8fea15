"""The figures are written as valid images of a sensible size, for every shape, without a display."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

from gelato.agents import observe
from gelato.errors import InputError
from gelato.scene import Axes, Scene
from gelato.scene.io import scene_from_dict
from gelato.trajectory import Trajectory
from gelato.viz import PlotStyle, plot_agents, plot_closest, plot_reshape

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

SCENE = scene_from_dict(
    {
        "objects": [
            {"name": "floor", "shape": "plane", "position": [0, 0, 0]},
            {"name": "table", "shape": "cuboid", "position": [0.0, 0.1, 0.35], "size": [1.0, 0.6, 0.04]},
            {"name": "mat", "shape": "plane", "position": [0.3, 0.2, 0.371], "size": [0.3, 0.2]},
            {
                "name": "red bowl",
                "shape": "cylinder",
                "position": [0.1, 0.2, 0.4],
                "radius": 0.07,
                "height": 0.06,
                "attributes": {"color": "red"},
            },
            {
                "name": "vase",
                "shape": "capsule",
                "position": [-0.25, -0.1, 0.5],
                "radius": 0.04,
                "height": 0.2,
                "quaternion_xyzw": [0.2588, 0.0, 0.0, 0.9659],
            },
            {"name": "lamp", "shape": "cone", "position": [0.35, -0.1, 0.47], "radius": 0.08, "height": 0.2},
            {"name": "orange", "shape": "sphere", "position": [-0.05, -0.12, 0.42], "radius": 0.05},
            {"name": "cup", "x": -0.4, "y": 0.25, "z": 0.395},
        ]
    }
)
SMALL = PlotStyle(figsize_in=(8.0, 4.5), dpi=50)


def _path(n: int = 60) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    return np.column_stack([-0.5 + s, 0.05 * np.sin(2 * np.pi * s), np.full(n, 0.55), np.full(n, 0.15)])


def _modified(path: np.ndarray) -> np.ndarray:
    out = path.copy()
    b = np.exp(-(((path[:, 0] - 0.1) / 0.1) ** 2))
    out[:, 1] += 0.1 * b
    out[:, 2] -= 0.05 * b
    out[:, 3] *= 1.0 - 0.5 * b
    return out


def png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, "not a PNG file"
    assert data[12:16] == b"IHDR"
    width, height = struct.unpack(">II", data[16:24])
    assert data.rstrip()[-8:-4] == b"IEND"
    return width, height


CONSTRAINTS = [
    {"type": "distance", "direction": "closer", "target": "red bowl"},
    {"type": "above", "target": "table"},
    {"type": "speed", "direction": "slower", "target": "red bowl", "within": 0.1},
]


def test_plot_reshape_writes_a_png_of_the_style_size(tmp_path: Path) -> None:
    path, modified = _path(), _modified(_path())
    verdict = observe(path, modified, SCENE, CONSTRAINTS)
    out = plot_reshape(
        path, modified, SCENE, CONSTRAINTS, tmp_path / "r.png", title="closer to the bowl", verdict=verdict
    )
    assert out == tmp_path / "r.png"
    w, h = png_size(out)
    style = PlotStyle()
    assert (w, h) == pytest.approx((style.figsize_in[0] * style.dpi, style.figsize_in[1] * style.dpi), abs=2)
    assert out.stat().st_size > 30_000  # a drawing, not an empty canvas


def test_plot_reshape_minimal_inputs(tmp_path: Path) -> None:
    two = np.array([[0.0, 0.0, 1.0, 0.0], [0.1, 0.0, 1.0, 0.0]])  # two waypoints, standing still
    out = plot_reshape(Trajectory(two), two, Scene(), None, tmp_path / "empty.png", style=SMALL)
    assert png_size(out) == (400, 225)
    out = plot_reshape(_path(), _path(), SCENE, [], tmp_path / "none.png", closest_for=[], style=SMALL)
    assert png_size(out)[0] == 400


def test_custom_axes_and_other_formats(tmp_path: Path) -> None:
    axes = Axes(
        right=np.array([0.0, -1.0, 0.0]), front=np.array([1.0, 0.0, 0.0]), up=np.array([0.0, 0.0, 1.0])
    )
    scene = Scene(SCENE.objects, axes)
    out = plot_reshape(_path(), _modified(_path()), scene, CONSTRAINTS[:1], tmp_path / "r.pdf", style=SMALL)
    assert out.read_bytes()[:5] == b"%PDF-"


def test_plot_agents_overlays_every_agent(tmp_path: Path) -> None:
    class Result:  # anything with a .trajectory, like an agent's result
        def __init__(self, trajectory: np.ndarray) -> None:
            self.trajectory = Trajectory(trajectory)

    path = _path()
    results = {
        "parallel": _modified(path),
        "sequential": Result(path + np.array([0.0, 0.05, 0.0, 0.0])),
        "priority": Trajectory(_modified(path) * [1.0, 0.5, 1.0, 1.0]),
    }
    out = plot_agents(path, results, SCENE, tmp_path / "agents.png", chosen="sequential", style=SMALL)
    assert png_size(out) == (400, 225)


def test_plot_closest(tmp_path: Path) -> None:
    out = plot_closest(_modified(_path()), SCENE, ["red bowl", "orange"], tmp_path / "c.png", style=SMALL)
    assert png_size(out)[0] > 0


def test_bad_targets_raise_input_errors(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="does not exist"):
        plot_reshape(_path(), _path(), SCENE, None, tmp_path / "missing" / "r.png")
    with pytest.raises(InputError, match="folder"):
        plot_agents(_path(), {}, SCENE, tmp_path)


def test_constraint_lines_name_failing_sanity_checks() -> None:
    from gelato.constraints import parse_constraints
    from gelato.viz.figures import _constraint_lines

    path = _path()
    moved_start = _modified(path)
    moved_start[0, :3] += 0.05
    verdict = observe(path, moved_start, SCENE, CONSTRAINTS[:1])
    lines = _constraint_lines(parse_constraints(CONSTRAINTS[:1], SCENE.names), verdict)
    assert lines[0].startswith("0: [ok] go closer to 'red bowl'")
    assert lines[-1].startswith("[FAILED]") and "fixed start" in lines[-1]
