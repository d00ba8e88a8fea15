"""The base of every constraint record: the fields all share, the spelling of directions."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

__all__ = ["DIRECTION_ALIASES", "DIRECTION_WORDS", "Base"]

#: the direction words of positions (resolved through the scene's ``axes``).
DIRECTION_WORDS = Literal["left", "right", "front", "back", "up", "down"]

# spellings accepted on input and normalised to the canonical word
DIRECTION_ALIASES = {
    "further": "farther",
    "away": "farther",
    "near": "closer",
    "nearer": "closer",
    "top": "up",
    "bottom": "down",
    "upper": "up",
    "lower": "down",
    "above": "up",
    "below": "down",
    "forward": "front",
    "forwards": "front",
    "backward": "back",
    "backwards": "back",
    "behind": "back",
    "quicker": "faster",
    "slow": "slower",
    "fast": "faster",
}


class Base(BaseModel):
    model_config = ConfigDict(extra="allow", frozen=True, str_strip_whitespace=True)

    intensity: float = Field(1.0, ge=0.0, le=10.0, description="0.7 slight, 1.0 plain, 1.5 strong")
    importance: float = Field(1.0, ge=0.0, le=10.0, description="weight for the priority agents")
    order: int | None = Field(None, ge=0, description="position in the user's sequence (0 first)")

    @field_validator("direction", mode="before", check_fields=False)
    @classmethod
    def _normalise_direction(cls, value: Any) -> Any:
        if isinstance(value, str):
            word = value.strip().lower()
            return DIRECTION_ALIASES.get(word, word)
        return value

    def describe(self) -> str:
        """The constraint in plain words, e.g. "go closer to 'red bowl' (intensity 1.0)"."""
        raise NotImplementedError

    def _suffix(self) -> str:
        bits = [f"intensity {self.intensity:g}"]
        if self.importance != 1.0:
            bits.append(f"importance {self.importance:g}")
        return " (" + ", ".join(bits) + ")"
