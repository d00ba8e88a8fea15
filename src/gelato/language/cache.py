"""A disk cache of LLM answers, so that evaluations with a model are reproducible and cheap to rerun.

One JSON file per answer, named by the SHA-256 of everything that determines it: the model, the
endpoint, the response format and every message sent (the prompts, the scene and the instructions).
Only answers that passed validation are stored; a file that no longer parses is ignored.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from pathlib import Path
from typing import Any

from gelato._jsonio import write_json

__all__ = ["AnswerCache", "cache_key", "default_cache_dir"]

log = logging.getLogger(__name__)


def default_cache_dir() -> Path:
    """``$GELATO_LLM_CACHE_DIR``, else ``$XDG_CACHE_HOME/gelato/llm``, else ``~/.cache/gelato/llm``."""
    explicit = os.environ.get("GELATO_LLM_CACHE_DIR")
    if explicit:
        return Path(explicit).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "gelato" / "llm"


def cache_key(**parts: Any) -> str:
    """SHA-256 (hex) of the parts, serialised canonically."""
    blob = json.dumps(parts, sort_keys=True, ensure_ascii=False, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode("utf-8")).hexdigest()


class AnswerCache:
    """Stores answers under ``directory/<key[:2]>/<key>.json``."""

    def __init__(self, directory: str | os.PathLike[str]) -> None:
        self.directory = Path(directory)

    def _path(self, key: str) -> Path:
        return self.directory / key[:2] / f"{key}.json"

    def get(self, key: str) -> dict[str, Any] | None:
        path = self._path(key)
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            return None
        except (OSError, ValueError) as exc:
            log.warning("ignoring unreadable cached LLM answer %s (%s)", path, exc)
            return None
        return data if isinstance(data, dict) else None

    def put(self, key: str, answer: dict[str, Any]) -> None:
        try:
            write_json(self._path(key), answer)
        except OSError as exc:  # a cache that cannot be written must not fail the parse
            log.warning("cannot write the LLM answer cache in %s (%s)", self.directory, exc)
