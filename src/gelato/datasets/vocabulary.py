"""The ImageNet-style object vocabulary that names LaTTe's point objects.

``data/object_classes.txt`` (shipped in the wheel) lists object classes, one a line, each with its
synonyms separated by commas. LaTTe names an object with a random synonym of a random ImageNet-1k
class, so names such as "Paralithodes camtschatica", "orang" or "Eskimo dog" occur; this list plays
that role (a subset of ImageNet's WordNet synonym sets).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np

from gelato.errors import ValidationError

__all__ = ["ObjectVocabulary", "object_vocabulary"]

_DATA_FILE = "object_classes.txt"


@dataclass(frozen=True)
class ObjectVocabulary:
    """Object classes, each a tuple of synonyms (at least one)."""

    classes: tuple[tuple[str, ...], ...]

    def __post_init__(self) -> None:
        if len(self.classes) < 6 or any(not c for c in self.classes):
            raise ValidationError("an object vocabulary needs at least 6 classes, each with a name")

    @classmethod
    def from_text(cls, text: str) -> ObjectVocabulary:
        """Parse lines ``name, synonym, ...``; blank lines and ``#`` comments are skipped."""
        classes = []
        for line in text.splitlines():
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            synonyms = tuple(s.strip() for s in line.split(",") if s.strip())
            if synonyms:
                classes.append(synonyms)
        return cls(tuple(classes))

    def sample_names(self, rng: np.random.Generator, k: int) -> list[str]:
        """``k`` distinct names: a random synonym of each of ``k`` distinct random classes.

        Two classes may share a synonym ("crane", the bird and the machine); a clash is redrawn so
        that the names stay unique within a scene.
        """
        if not 0 <= k <= len(self.classes):
            raise ValidationError(f"cannot draw {k} names from {len(self.classes)} classes")
        while True:
            picked = rng.choice(len(self.classes), size=k, replace=False)
            names = [self.classes[i][int(rng.integers(len(self.classes[i])))] for i in picked]
            if len(set(names)) == k:
                return names


@lru_cache(maxsize=1)
def object_vocabulary() -> ObjectVocabulary:
    """The vocabulary shipped with gelato (read once)."""
    text = resources.files("gelato.datasets").joinpath(f"data/{_DATA_FILE}").read_text(encoding="utf-8")
    return ObjectVocabulary.from_text(text)
