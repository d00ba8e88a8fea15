"""The independent checker as the benchmarks load it (run as ``python benchmarks/<name>.py``, which puts
this folder on the import path): from its file, not through any package, so that a benchmark run against
another source tree (``PYTHONPATH=/other/src``) still judges with this tree's checker."""

from __future__ import annotations

import importlib.util
import json
import os
import re
import sys
from pathlib import Path
from types import ModuleType

DEFAULT_CHECKER = Path(__file__).resolve().parents[1] / "tests" / "agents" / "independent.py"

_checker: ModuleType | None = None


def load_checker(path: str | os.PathLike[str]) -> ModuleType:
    """The independent checker module from its file (loaded once per process)."""
    global _checker
    if _checker is None or _checker.__file__ != str(path):
        spec = importlib.util.spec_from_file_location("independent_checker", str(path))
        if spec is None or spec.loader is None:
            raise SystemExit(f"cannot load the checker {path}")
        mod = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = mod  # dataclasses look their module up
        spec.loader.exec_module(mod)
        _checker = mod
    return _checker


def rule_key(rule: str) -> str:
    """A checker finding's rule without direction word, object name or numbers: ``cartesian``,
    ``amount``, ``clearance``, ``sharp turns``, ..."""
    head = rule.split(":")[0].strip()
    head = re.sub(r" (to|of) '.*'$", "", head)
    first = head.split(" ")[0]
    return first if first in ("cartesian", "speed", "distance", "profile", "above", "below") else head


def write_report(path: Path | None, out: object) -> None:
    """The load average after the run, and the numbers as JSON at ``path`` (when given)."""
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(out, indent=1, default=str), encoding="utf-8")
        print(f"wrote {path}")
