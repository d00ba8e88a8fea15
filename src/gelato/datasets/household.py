"""Household tabletop scenes of exact primitives for DS.1–DS.3 (metres, robot base frame, z up).

A table (a thin cuboid, random size, height and yaw) carries 3–7 objects — bowls, cups, vases, bottles,
plates (cylinders), books and boxes (cuboids), balls (spheres), cones — of random size, position and
yaw; cups and bottles sometimes lie on their side. Sometimes a shelf board or a lamp shade (a cone)
hangs above the table, the targets of ``below`` commands. Objects are named by colour and category
("red bowl", "blue bowl") and carry ``color``, ``fragile`` and ``category`` attributes.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.scene import Scene, scene_from_dict

__all__ = [
    "COLORS",
    "OVERHEAD",
    "TABLETOP",
    "Category",
    "HouseholdConfig",
    "HouseholdScene",
    "household_scene",
]

COLORS = ("red", "blue", "green", "yellow", "white", "black", "orange", "purple", "grey", "pink", "brown")


@dataclass(frozen=True)
class Category:
    """A kind of household object: its primitive and the uniform ranges of its parameters (metres)."""

    shape: str
    fragile: bool
    params_m: Mapping[str, tuple[float, float]]  #: radius / height, or size as lx, ly, lz
    lying_probability: float = 0.0  #: chance of lying on its side (cylinders)


#: category -> how it is built: the one table of tabletop objects.
TABLETOP: dict[str, Category] = {
    "bowl": Category("cylinder", True, {"radius": (0.06, 0.10), "height": (0.04, 0.08)}),
    "cup": Category("cylinder", True, {"radius": (0.03, 0.045), "height": (0.08, 0.12)}, 0.15),
    "vase": Category("cylinder", True, {"radius": (0.04, 0.07), "height": (0.18, 0.30)}),
    "bottle": Category("cylinder", True, {"radius": (0.03, 0.04), "height": (0.20, 0.30)}, 0.25),
    "plate": Category("cylinder", True, {"radius": (0.09, 0.13), "height": (0.015, 0.025)}),
    "book": Category("cuboid", False, {"lx": (0.15, 0.24), "ly": (0.11, 0.17), "lz": (0.02, 0.05)}),
    "box": Category("cuboid", False, {"lx": (0.08, 0.20), "ly": (0.08, 0.20), "lz": (0.06, 0.15)}),
    "ball": Category("sphere", False, {"radius": (0.03, 0.08)}),
    "cone": Category("cone", False, {"radius": (0.04, 0.08), "height": (0.10, 0.20)}),
}
#: things hanging above the table (their height above the table top is drawn separately).
OVERHEAD: dict[str, Category] = {
    "shelf": Category("cuboid", False, {"lx": (0.40, 0.70), "ly": (0.20, 0.30), "lz": (0.02, 0.03)}),
    "lamp": Category("cone", True, {"radius": (0.08, 0.12), "height": (0.10, 0.15)}),
}


@dataclass(frozen=True)
class HouseholdConfig:
    """Scene sizes (metres) and counts."""

    objects: tuple[int, int] = (3, 8)  #: tabletop objects U{3..7}
    overhead_probability: float = 0.35  #: chance of one shelf or lamp above the table
    table_size_m: tuple[tuple[float, float], ...] = ((0.9, 1.4), (0.6, 0.9), (0.03, 0.05))
    table_top_m: tuple[float, float] = (0.70, 0.78)  #: height of the table top
    table_yaw_rad: float = 0.3  #: |yaw| of the table at most
    overhead_height_m: tuple[float, float] = (0.42, 0.58)  #: above the table top
    gap_m: float = 0.03  #: free space between object footprints
    decimals: int = 4  #: written precision (0.1 mm)


@dataclass(frozen=True)
class HouseholdScene:
    """A generated scene: its JSON objects, the parsed :class:`Scene`, and the table's frame."""

    objects: list[dict[str, Any]]
    scene: Scene
    top_z: float  #: table top height, metres
    table_center: NDArray[np.float64]  #: ``(3,)`` centre of the table top surface
    table_axes: NDArray[np.float64]  #: ``(2, 3)`` the table's long and short horizontal axes
    table_half: tuple[float, float]  #: half extents along those axes
    tabletop: tuple[str, ...] = ()
    overhead: tuple[str, ...] = ()
    categories: Mapping[str, str] = field(default_factory=dict)  #: name -> category


def _quaternion(yaw: float, lying: bool) -> list[float]:
    """``[x, y, z, w]`` of a yaw about world z, after (if ``lying``) a quarter turn about local x."""
    cz, sz = np.cos(yaw / 2), np.sin(yaw / 2)
    if not lying:
        return [0.0, 0.0, float(sz), float(cz)]
    c = s = np.sqrt(0.5)  # q_yaw ⊗ q_x(90°), q_x = [s, 0, 0, c]
    return [float(cz * s), float(sz * s), float(sz * c), float(cz * c)]


def _draw_params(rng: np.random.Generator, category: Category, d: int) -> dict[str, Any]:
    values = {k: round(float(rng.uniform(*r)), d) for k, r in category.params_m.items()}
    if category.shape == "cuboid":
        return {"size": [values["lx"], values["ly"], values["lz"]]}
    return values


def _footprint(shape: str, params: Mapping[str, Any], lying: bool) -> tuple[float, float]:
    """(radius of the xy bounding circle, height of the centre above the supporting surface)."""
    if shape == "cuboid":
        lx, ly, lz = params["size"]
        return 0.5 * float(np.hypot(lx, ly)), 0.5 * lz
    if shape == "sphere":
        return params["radius"], params["radius"]
    r, h = params["radius"], params["height"]
    if lying:
        return float(np.hypot(0.5 * h, r)), r
    return r, 0.5 * h


def _place(
    rng: np.random.Generator,
    half: tuple[float, float],
    radius: float,
    placed: list[tuple[float, float, float]],
    gap: float,
    tries: int = 32,
) -> tuple[float, float] | None:
    """A free spot ``(x, y)`` in the table frame for a footprint of ``radius``, or None after ``tries``."""
    if radius >= min(half):
        return None
    xy = rng.uniform(-1.0, 1.0, size=(tries, 2)) * (np.array(half) - radius)
    if placed:
        others = np.array(placed)
        dist = np.hypot(xy[:, None, 0] - others[None, :, 0], xy[:, None, 1] - others[None, :, 1])
        free = np.flatnonzero((dist >= radius + others[None, :, 2] + gap).all(axis=1))
        if not len(free):
            return None
        xy = xy[free]
    return float(xy[0, 0]), float(xy[0, 1])


def household_scene(rng: np.random.Generator, config: HouseholdConfig) -> HouseholdScene:
    """Draw one tabletop scene."""
    d = config.decimals
    size = [round(float(rng.uniform(*r)), d) for r in config.table_size_m]
    top = float(rng.uniform(*config.table_top_m))
    yaw_table = float(rng.uniform(-config.table_yaw_rad, config.table_yaw_rad))
    axes = np.array(
        [[np.cos(yaw_table), np.sin(yaw_table), 0.0], [-np.sin(yaw_table), np.cos(yaw_table), 0.0]]
    )
    center = np.array([rng.uniform(-0.1, 0.1), rng.uniform(0.35, 0.55), top])
    table_pos = center - np.array([0.0, 0.0, size[2] / 2])
    objects: list[dict[str, Any]] = [
        {
            "name": "table",
            "shape": "cuboid",
            "position": np.round(table_pos, d).tolist(),
            "quaternion_xyzw": np.round(_quaternion(yaw_table, False), 6).tolist(),
            "size": size,
            "attributes": {"color": "brown", "fragile": False, "category": "table"},
        }
    ]
    categories = {"table": "table"}
    half = (size[0] / 2, size[1] / 2)
    placed: list[tuple[float, float, float]] = []
    used: set[str] = set()
    kinds = list(TABLETOP)
    tabletop: list[str] = []
    for _ in range(int(rng.integers(*config.objects))):
        cat_name = kinds[int(rng.integers(len(kinds)))]
        cat = TABLETOP[cat_name]
        params = _draw_params(rng, cat, d)
        lying = bool(rng.random() < cat.lying_probability)
        radius, lift = _footprint(cat.shape, params, lying)
        spot = _place(rng, half, radius, placed, config.gap_m)
        free = [c for c in COLORS if f"{c} {cat_name}" not in used]
        if spot is None or not free:
            continue
        placed.append((spot[0], spot[1], radius))
        color = free[int(rng.integers(len(free)))]
        name = f"{color} {cat_name}"
        used.add(name)
        position = center + spot[0] * axes[0] + spot[1] * axes[1] + np.array([0.0, 0.0, lift])
        objects.append(
            {
                "name": name,
                "shape": cat.shape,
                "position": np.round(position, d).tolist(),
                "quaternion_xyzw": np.round(
                    _quaternion(float(rng.uniform(-np.pi, np.pi)), lying), 6
                ).tolist(),
                **params,
                "attributes": {"color": color, "fragile": cat.fragile, "category": cat_name},
            }
        )
        categories[name] = cat_name
        tabletop.append(name)
    overhead: list[str] = []
    if rng.random() < config.overhead_probability:
        cat_name = list(OVERHEAD)[int(rng.integers(len(OVERHEAD)))]
        cat = OVERHEAD[cat_name]
        params = _draw_params(rng, cat, d)
        local = (rng.uniform(-0.5, 0.5) * half[0], rng.uniform(-0.5, 0.5) * half[1])
        height = float(rng.uniform(*config.overhead_height_m))
        position = center + local[0] * axes[0] + local[1] * axes[1] + np.array([0.0, 0.0, height])
        objects.append(
            {
                "name": cat_name,
                "shape": cat.shape,
                "position": np.round(position, d).tolist(),
                "quaternion_xyzw": np.round(_quaternion(yaw_table, False), 6).tolist(),
                **params,
                "attributes": {"color": "white", "fragile": cat.fragile, "category": cat_name},
            }
        )
        categories[cat_name] = cat_name
        overhead.append(cat_name)
    scene = scene_from_dict({"objects": objects}, source="generated scene")
    return HouseholdScene(
        objects=objects,
        scene=scene,
        top_z=round(top, d),
        table_center=center,
        table_axes=axes,
        table_half=half,
        tabletop=tuple(tabletop),
        overhead=tuple(overhead),
        categories=categories,
    )
