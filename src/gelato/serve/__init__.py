"""``gelato serve``: the pipeline as an HTTP JSON service (FastAPI + uvicorn, the ``serve`` extra).

- :mod:`~gelato.serve.app` — the app: endpoints, the status of each error, the warm-up.
- :mod:`~gelato.serve.jobs` — the work of each endpoint, bytes in, bytes out (no HTTP in it).
- :mod:`~gelato.serve.limits` — what one request may ask for, and the refusals.
- :mod:`~gelato.serve.workers` — the bounded pool of worker threads.
- :mod:`~gelato.serve.spec` — what the OpenAPI page says of the bodies and errors.

``create_app`` and ``ServeConfig`` need FastAPI; they are imported when first used, so the limits
(and ``gelato serve --help``) work without the extra.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from gelato.serve.limits import Limits, RequestError

if TYPE_CHECKING:
    from gelato.serve.app import ServeConfig, create_app

__all__ = ["Limits", "RequestError", "ServeConfig", "create_app"]


def __getattr__(name: str) -> Any:
    if name in ("ServeConfig", "create_app"):
        from gelato.serve import app

        return getattr(app, name)
    raise AttributeError(f"module 'gelato.serve' has no attribute {name!r}")
