"""An ExTraCT-style baseline: match the instruction to one textual feature, apply its fixed deformation.

ExTraCT (Yow et al., RA-L 2024) describes every modification it can make by a short text — a
*feature description* such as "move closer to the red bowl", generated from feature templates and
the names of the objects in the scene — picks the description most similar to the user's sentence,
and applies that feature's pre-defined deformation function with a fixed magnitude. Our version,
written from that description:

1. **Descriptions.** Every template of :data:`FEATURES` is filled with every object name of the
   scene (templates without ``{obj}`` once).
2. **Matching.** The similarity of two lower-cased, punctuation-free strings is
   ``0.5 * token_set_ratio + 0.5 * ratio`` (rapidfuzz, 0–100): a string similarity stands in for the
   sentence-embedding similarity of the original, since no embedding model is available offline.
   The best description wins; ties go to the earlier feature. Exactly one feature is applied, so a
   sentence with several commands gets only its best-matching one, and commands no template covers
   (above / below, metric targets) get the closest template regardless.
3. **Deformation** (:class:`ExtractConfig`, fixed magnitudes, intensity words ignored). With ``s_i``
   the arc length of waypoint ``i``, ``L`` the path length and ``i*`` the waypoint nearest the
   object's centre (objects are points to ExTraCT), the weight is a Gaussian along the path,
   ``g_i = exp(−(s_i − s_i*)² / (2 (σ L)²)) · r_i``, and ``r_i`` a smoothstep from 0 at the fixed start
   to 1 after ``ramp_fraction · L``:

   * closer / farther: ``p_i ± a_d g_i û_i``, ``û_i`` the unit vector to the object's centre (closer
     never passes the centre);
   * a direction word: ``p_i + a_c r_i u`` (the whole path, faded in from the start);
   * slower / faster near an object: ``v_i · f^{g_i}``; without an object ``v_i · f^{r_i}``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from rapidfuzz import fuzz

from gelato.scene import Scene

__all__ = ["FEATURES", "ExtractConfig", "ExtractResult", "extract_baseline", "match_feature"]

#: feature -> (constraint type, direction, needs an object, textual descriptions)
FEATURES: dict[str, tuple[str, str, bool, tuple[str, ...]]] = {
    "closer": ("distance", "closer", True, (
        "move closer to the {obj}", "go near the {obj}", "pass close to the {obj}",
        "keep a smaller distance from the {obj}", "get closer to the {obj}",
    )),
    "farther": ("distance", "farther", True, (
        "move away from the {obj}", "stay away from the {obj}", "keep a bigger distance from the {obj}",
        "go further from the {obj}", "avoid the {obj}",
    )),
    "slower_near": ("speed", "slower", True, (
        "slow down near the {obj}", "go slower when passing the {obj}", "reduce the speed near the {obj}",
    )),
    "faster_near": ("speed", "faster", True, (
        "speed up near the {obj}", "go faster when passing the {obj}", "increase the speed near the {obj}",
    )),
    "slower": ("speed", "slower", False, ("slow down", "go slower", "reduce the speed")),
    "faster": ("speed", "faster", False, ("speed up", "go faster", "increase the speed")),
    "left": ("cartesian", "left", False, ("move to the left", "go left", "stay on the left")),
    "right": ("cartesian", "right", False, ("move to the right", "go right", "stay on the right")),
    "front": ("cartesian", "front", False, ("move to the front", "go forward", "stay in the front")),
    "back": ("cartesian", "back", False, ("move to the back", "go backward", "stay in the back")),
    "up": ("cartesian", "up", False, ("move up", "go higher", "stay on the top")),
    "down": ("cartesian", "down", False, ("move down", "go lower", "stay on the bottom")),
}  # fmt: skip

_PUNCT = re.compile(r"[^\w\s]")


@dataclass(frozen=True)
class ExtractConfig:
    """The fixed deformation magnitudes (in the dataset's units: metres and m/s, or LaTTe's)."""

    distance: float = 0.05  #: displacement towards / away from the object at the Gaussian's peak
    cartesian: float = 0.05  #: shift along a direction word
    slower_factor: float = 0.6  #: speed multiplier of "slower" at the peak
    faster_factor: float = 1.4  #: speed multiplier of "faster" at the peak
    width_fraction: float = 0.1  #: sigma of the Gaussian along the path, fraction of its length
    ramp_fraction: float = 0.1  #: the fade-in from the fixed start, fraction of the length


@dataclass(frozen=True)
class ExtractResult:
    """The baseline's answer: the deformed path and the feature it chose.

    Attributes:
        trajectory: ``(N, 4)`` the deformed path.
        feature: the chosen feature (a key of :data:`FEATURES`).
        target: the object of the chosen description (None for object-free features).
        description: the winning description text.
        score: its similarity (0–100).
    """

    trajectory: NDArray[np.float64]
    feature: str
    target: str | None
    description: str
    score: float

    def constraint(self) -> dict[str, Any]:
        """The chosen feature as a constraint record (for comparing with the expected constraints)."""
        kind, direction, _, _ = FEATURES[self.feature]
        out: dict[str, Any] = {"type": kind, "direction": direction, "intensity": 1.0}
        if self.target is not None:
            out["target"] = self.target
        return out


def _clean(text: str) -> str:
    return " ".join(_PUNCT.sub(" ", text.lower()).split())


def match_feature(instruction: str, names: list[str]) -> tuple[str, str | None, str, float]:
    """The best ``(feature, target, description, score)`` for an instruction among the scene's names."""
    query = _clean(instruction)
    best: tuple[float, str, str | None, str] = (-1.0, "", None, "")
    for feature, (_, _, needs_object, templates) in FEATURES.items():
        for template in templates:
            for name in names if needs_object else [None]:
                text = template.format(obj=name) if name is not None else template
                score = 0.5 * fuzz.token_set_ratio(query, _clean(text)) + 0.5 * fuzz.ratio(
                    query, _clean(text)
                )
                if score > best[0]:
                    best = (score, feature, name, text)
    return best[1], best[2], best[3], best[0]


def _smoothstep(x: NDArray[np.float64]) -> NDArray[np.float64]:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def extract_baseline(
    trajectory: ArrayLike, scene: Scene, instruction: str, config: ExtractConfig | None = None
) -> ExtractResult:
    """Deform ``trajectory`` ``(N, 4)`` by the feature whose description best matches ``instruction``."""
    cfg = config or ExtractConfig()
    w = np.array(trajectory, dtype=np.float64)
    feature, target, text, score = match_feature(instruction, scene.names)
    kind, direction, _, _ = FEATURES[feature]
    p = w[:, :3]
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    length = max(float(arc[-1]), 1e-9)
    ramp = _smoothstep(arc / (cfg.ramp_fraction * length)) if cfg.ramp_fraction > 0 else np.ones(len(w))
    ramp[0] = 0.0
    weight = ramp
    if target is not None:
        centre = scene.object(target).position
        nearest = int(np.argmin(np.linalg.norm(p - centre, axis=1)))
        sigma = cfg.width_fraction * length
        weight = np.exp(-((arc - arc[nearest]) ** 2) / (2.0 * sigma * sigma)) * ramp
    if kind == "distance":
        to_centre = centre - p
        dist = np.linalg.norm(to_centre, axis=1)
        unit = to_centre / np.maximum(dist, 1e-12)[:, None]
        step = cfg.distance * weight
        step = np.minimum(step, dist) if direction == "closer" else -step
        w[:, :3] = p + step[:, None] * unit
    elif kind == "cartesian":
        w[:, :3] = p + (cfg.cartesian * ramp)[:, None] * scene.axes.direction(direction)[None, :]
    else:
        factor = cfg.slower_factor if direction == "slower" else cfg.faster_factor
        w[:, 3] = w[:, 3] * factor**weight
    return ExtractResult(w, feature, target, text, float(score))
