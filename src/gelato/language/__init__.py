"""Language layer: instruction text -> verifiable constraints (``shared/contracts.md``).

Two backends share one output, ``{"constraints": [...], "unsupported": [...]}``:

- ``embedded`` (the default): a grammar-driven parser with lexicons, grounding and priority rules;
  offline, deterministic, no model weights;
- ``llm``: any OpenAI-compatible chat endpoint, with structured output, validation, retries and a
  disk cache (:mod:`gelato.language.llm`).
"""

from typing import TYPE_CHECKING, Any

from gelato.language.dispatch import BACKENDS, parse_instruction, parse_instructions
from gelato.language.grounding import Grounder
from gelato.language.priority import PriorityConfig

if TYPE_CHECKING:
    from gelato.language.llm import LLMConfig

__all__ = [
    "BACKENDS",
    "Grounder",
    "LLMConfig",
    "PriorityConfig",
    "parse_instruction",
    "parse_instructions",
]


def __getattr__(name: str) -> Any:
    # the LLM backend's module (prompts, answer schema, cache) is imported only when it is used
    if name == "LLMConfig":
        from gelato.language.llm import LLMConfig

        return LLMConfig
    raise AttributeError(f"module 'gelato.language' has no attribute {name!r}")
