"""Language layer: instruction text -> verifiable constraints (``shared/contracts.md``).

Two backends share one output, ``{"constraints": [...], "unsupported": [...]}``:

- ``embedded`` (the default): a grammar-driven parser with lexicons, grounding and priority rules;
  offline, deterministic, no model weights;
- ``llm``: any OpenAI-compatible chat endpoint, with structured output, validation, retries and a
  disk cache (:mod:`gelato.language.llm`).
"""

from gelato.language.dispatch import BACKENDS, parse_instruction, parse_instructions
from gelato.language.grounding import Grounder
from gelato.language.llm import LLMConfig
from gelato.language.priority import PriorityConfig

__all__ = [
    "BACKENDS",
    "Grounder",
    "LLMConfig",
    "PriorityConfig",
    "parse_instruction",
    "parse_instructions",
]
