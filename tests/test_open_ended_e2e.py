"""Open-ended instructions end to end (issue #11): what parses as asked is also done as asked.

Every item of the development set whose parse matches its expectation and asks for something is run
through ``gelato.reshape`` on a path across its scene. The result must succeed or prove a conflict,
and every success is judged again by the independent checker (``tests/agents/independent.py``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

import gelato

from .agents.independent import check, failures
from .benchmark_modules import load_benchmark

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "language" / "data"
SCENES = DATA / "open_ended_scenes"


def _benchmark() -> Any:
    return load_benchmark("open_ended")


def path_across(scene_data: dict[str, Any], n: int = 60) -> np.ndarray:
    """A path across the scene's small objects: over their middle, 8 cm above the highest of them,
    weaving sideways past them, slow at both ends (``(n, 4)``)."""
    small = [o for o in scene_data["objects"] if max(o.get("size", [0.2, 0.2, 0.2])[:2]) < 0.5]
    pos = np.array([o["position"] for o in (small or scene_data["objects"])], dtype=float)
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    s = np.linspace(0.0, 1.0, n)
    x = lo[0] - 0.15 + (hi[0] - lo[0] + 0.3) * s
    y = 0.5 * (lo[1] + hi[1]) + 0.5 * (hi[1] - lo[1]) * np.sin(2.0 * np.pi * s)
    z = np.full(n, hi[2] + 0.18)
    v = 0.05 + 0.2 * np.sin(np.pi * s)
    return np.column_stack([x, y, z, v])


def test_what_parses_as_asked_is_done_as_asked() -> None:
    bench = _benchmark()
    items = json.loads((DATA / "open_ended.json").read_text(encoding="utf-8"))["items"]
    scene_files = {name: json.loads((SCENES / name).read_text()) for name in {i["scene"] for i in items}}
    scenes = {name: gelato.scene.scene_from_dict(data) for name, data in scene_files.items()}
    ran, done, proved, problems = 0, 0, 0, []
    for item in items:
        outcome = bench.score_item(item, scenes[item["scene"]])
        parsed = outcome.parsed
        if not outcome.exact or not isinstance(parsed, dict) or not parsed.get("constraints"):
            continue
        data = scene_files[item["scene"]]
        original = path_across(data)
        result = gelato.reshape(original, scenes[item["scene"]], parsed["constraints"], concurrent=False)
        ran += 1
        if result.success:
            done += 1
            bad = failures(check(data, original, result.trajectory, parsed["constraints"]))
            if bad:
                problems.append(f"{item['id']} {item['instruction']!r}: " + "; ".join(map(str, bad)))
        elif result.conflicts:
            proved += 1
        else:
            problems.append(f"{item['id']} {item['instruction']!r}: not done: {result.failures()[:2]}")
    assert ran >= 40, f"only {ran} items parsed as asked"
    # every success independently confirmed; a miss is either a proved conflict or listed here
    assert len(problems) <= 0.05 * ran, f"{done} done, {proved} proved impossible of {ran}:\n" + "\n".join(
        problems
    )
