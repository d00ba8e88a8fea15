"""placeholder"""

from dataclasses import dataclass


@dataclass(frozen=True)
class LLMConfig:
    model: str = ""

    @classmethod
    def from_env(cls, **kw):
        return cls(**kw)
