"""The HTTP service of ``gelato serve``: a FastAPI app over the pipeline (``shared/contracts.md``).

``GET /health``, ``GET /schema``, ``POST /parse``, ``POST /reshape`` and the OpenAPI page ``/docs``.
Work runs in a bounded pool of worker threads (:mod:`gelato.serve.workers`), never on the event loop;
one small reshape at start-up, in its own thread, loads the compiled kernels (``/health`` says when).
Every refusal and failure answers ``{"error": "one sentence"}`` with its status (the table
:data:`STATUS_OF_ERROR`); nothing a request sends stops the server.
"""

from __future__ import annotations

import asyncio
import logging
import os
import threading
import time
from collections.abc import AsyncIterator, Callable, Mapping
from contextlib import asynccontextmanager
from dataclasses import asdict, dataclass, field
from functools import partial
from typing import Annotated, Any

from fastapi import FastAPI, Query, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.requests import ClientDisconnect

from gelato._version import __version__
from gelato.errors import GelatoError, LLMError
from gelato.serve.jobs import Answer, parse_job, reshape_job, warm_up
from gelato.serve.limits import Limits, RequestError
from gelato.serve.spec import PARSE_BODY, RESHAPE_BODY, error_responses
from gelato.serve.workers import WorkerPool

__all__ = ["DRAIN_BYTES", "ENDPOINTS", "STATUS_OF_ERROR", "ServeConfig", "create_app", "one_sentence"]

logger = logging.getLogger(__name__)

#: error class -> HTTP status, the first match wins (a RequestError carries its own status).
STATUS_OF_ERROR: tuple[tuple[type[BaseException], int], ...] = (
    (LLMError, 502),  # the LLM backend, an upstream of the server's own: not the client's fault
    (GelatoError, 422),  # bad input, as `gelato reshape` exits 2 for it
)

#: what the server answers, for the message of a 404 / 405
ENDPOINTS = ("GET /health", "GET /schema", "POST /parse", "POST /reshape", "GET /docs")

_MAX_SENTENCE = 600  # characters: an error message echoes input (names), never a whole body

#: bytes past ``max_body_bytes`` read and discarded before a 413, so that a client still sending its
#: body can read the answer (:func:`_read_body`); a body declared larger than that gets the 413 at once
DRAIN_BYTES = 64 * 1024 * 1024


@dataclass(frozen=True)
class ServeConfig:
    """How the service runs (``gelato serve``'s options).

    Attributes:
        limits: what one request may ask for.
        max_concurrency: worker threads, the most requests computed at once (the default suits 2 cores;
            the kernels hold the GIL, so more threads than cores buy nothing).
        max_queue: requests that may wait for a worker; beyond that the answer is 503 with
            ``Retry-After``.
        language: parser options (``backend``, ``llm_config``, ``fallback``), as
            :func:`gelato.cli._common.language_options` returns them.
        retry_after_s: the ``Retry-After`` of a 503, seconds.
        processes: server processes sharing the port (``--processes``; each has this configuration).
    """

    limits: Limits = field(default_factory=Limits)
    max_concurrency: int = 2
    max_queue: int = 16
    language: Mapping[str, Any] = field(default_factory=lambda: {"backend": "embedded"})
    retry_after_s: int = 1
    processes: int = 1

    def __post_init__(self) -> None:
        if self.max_concurrency < 1 or self.max_queue < 0 or self.retry_after_s < 1 or self.processes < 1:
            raise GelatoError(
                "the server needs max_concurrency >= 1, max_queue >= 0, retry_after_s >= 1 and processes >= 1"
            )


def one_sentence(text: object) -> str:
    """``text`` on one line, ending with a full stop, at most a few hundred characters."""
    line = " ".join(str(text).split())
    if len(line) > _MAX_SENTENCE:
        line = line[: _MAX_SENTENCE - 1].rstrip() + "…"
    return line if line.endswith((".", "?", "!")) else line + "."


def _error(status: int, message: object, retry_after_s: int | None = None) -> JSONResponse:
    headers = {"Retry-After": str(retry_after_s)} if retry_after_s is not None else {}
    if status in (408, 413):  # the body was not read to its end: the connection cannot be reused
        headers["Connection"] = "close"
    return JSONResponse({"error": one_sentence(message)}, status_code=status, headers=headers)


def _answer_of(exc: BaseException) -> JSONResponse:
    """The response to an exception raised by a request's work."""
    if isinstance(exc, RequestError):
        return _error(exc.status, exc, exc.retry_after_s)
    for kind, status in STATUS_OF_ERROR:
        if isinstance(exc, kind):
            return _error(status, exc)
    logger.error("internal error while answering a request", exc_info=exc)
    return _error(
        500, f"internal error ({type(exc).__name__}: {one_sentence(exc)[:-1]}); the server logged it"
    )


def _header_text(text: str) -> str:
    return text.encode("ascii", "replace").decode("ascii")[:_MAX_SENTENCE]


class _Service:
    """The state behind the endpoints: the worker pool, the warm-up, the cached schema."""

    def __init__(
        self,
        config: ServeConfig,
        warmup: Callable[[], float],
        on_ready: Callable[[float | None, str | None], None] | None,
    ) -> None:
        self.config = config
        self.pool = WorkerPool(config.max_concurrency, config.max_queue)
        self.ready = threading.Event()
        self.warmup_s: float | None = None
        self.warmup_error: str | None = None
        self._warmup = warmup
        self._on_ready = on_ready
        self._schemas: dict[bool, dict[str, Any]] = {}

    def start(self) -> None:
        self.pool.start()
        threading.Thread(target=self._warm, name="gelato-serve-warmup", daemon=True).start()

    def stop(self) -> None:
        self.pool.stop()

    def _warm(self) -> None:
        try:
            self.warmup_s = self._warmup()
            logger.info("kernels warm in %.2f s", self.warmup_s)
        except Exception as exc:  # the server still answers; /health says the warm-up failed
            logger.error("the warm-up reshape failed", exc_info=exc)
            self.warmup_error = one_sentence(f"{type(exc).__name__}: {exc}")
        self.ready.set()
        if self._on_ready is not None:
            self._on_ready(self.warmup_s, self.warmup_error)

    def schema(self, item: bool) -> dict[str, Any]:
        if item not in self._schemas:
            from gelato.constraints import constraint_json_schema

            self._schemas[item] = constraint_json_schema(as_list=not item)
        return self._schemas[item]

    async def run(self, request: Request, job: Callable[[bytes], Answer]) -> Response:
        """Read the body within the limits, run ``job`` on it in the pool, answer within the time limit."""
        limits = self.config.limits
        loop = asyncio.get_running_loop()
        deadline = loop.time() + limits.timeout_s
        marks = {"arrived": time.perf_counter()}

        def timed_job(body: bytes) -> Answer:
            marks["started"] = time.perf_counter()
            try:
                return job(body)
            finally:
                marks["finished"] = time.perf_counter()

        try:
            body = await _read_body(request, limits, deadline - loop.time())
            marks["read"] = time.perf_counter()
            future = self.pool.try_submit(partial(timed_job, body))
            if future is None:
                stats = self.pool.stats()
                raise RequestError(
                    503,
                    f"the server is busy ({stats.running} requests computing, {stats.queued} waiting, "
                    f"the most it takes); retry in {self.config.retry_after_s} s",
                    retry_after_s=self.config.retry_after_s,
                )
            try:
                answer = await asyncio.wait_for(asyncio.wrap_future(future), max(deadline - loop.time(), 0))
            except asyncio.TimeoutError:
                self.pool.abandon(future)
                raise RequestError(
                    504,
                    f"the request took longer than this server's limit of {limits.timeout_s:g} s and was "
                    "abandoned; send fewer waypoints, objects or constraints",
                ) from None
            except asyncio.CancelledError:  # the server is stopping or the client went away
                self.pool.abandon(future)
                raise
        except Exception as exc:  # (CancelledError is no Exception: it goes on up)
            return _answer_of(exc)
        response = Response(content=answer.body, media_type="application/json")
        response.headers["Server-Timing"] = _server_timing(marks, time.perf_counter())
        for text in answer.warnings:
            logger.warning("%s", text)
            response.headers.append("X-Gelato-Warning", _header_text(text))
        return response


def _server_timing(marks: dict[str, float], now: float) -> str:
    """``Server-Timing`` (ms): reading the body, waiting for a worker, the job, back to the event loop."""
    spans = (
        ("read", marks["arrived"], marks["read"]),
        ("queue", marks["read"], marks["started"]),
        ("job", marks["started"], marks["finished"]),
        ("return", marks["finished"], now),
    )
    return ", ".join(f"{name};dur={(end - start) * 1e3:.2f}" for name, start, end in spans)


async def _read_body(request: Request, limits: Limits, timeout_s: float) -> bytes:
    """The request body, read within the size and time limits (413 and 408 past them).

    A body over the size limit is read to its end and discarded (up to :data:`DRAIN_BYTES` past the
    limit, within the time left) before the 413 goes out. Left unread, it would make the 413 undeliverable:
    the answer closes the connection, and closing a socket that holds unread data makes the kernel
    reset the connection, so a client still sending its body gets ECONNRESET or EPIPE from its send
    instead of reading the answer. Read to its end, the connection closes cleanly after the 413.
    """
    limit = limits.max_body_bytes
    too_large = RequestError(413, f"the request body is larger than this server takes ({limit} bytes)")
    text = request.headers.get("content-length", "")
    declared = int(text) if text.isdigit() else None
    waiting = "100-continue" in request.headers.get("expect", "").lower()
    # the 413 at once, nothing read: for a client that waits for "100 Continue" (it has sent no body
    # and sends none unless asked, which the first read would do), and for a body too large to read
    if declared is not None and declared > limit and (waiting or declared > limit + DRAIN_BYTES):
        raise too_large
    chunks: list[bytes] = []
    size = 0

    async def read() -> None:
        nonlocal size
        async for chunk in request.stream():
            size += len(chunk)
            if size <= limit:
                chunks.append(chunk)
            elif size > limit + DRAIN_BYTES:  # enough: answer, whatever the kernel does to the rest
                return
            elif chunks:
                chunks.clear()  # over the limit: the rest is read only to be discarded

    try:
        await asyncio.wait_for(read(), max(timeout_s, 0))
    except asyncio.TimeoutError:
        if size > limit:
            raise too_large from None
        raise RequestError(
            408, f"the request body did not arrive within this server's limit of {limits.timeout_s:g} s"
        ) from None
    except ClientDisconnect:  # nobody reads the answer; this keeps it out of the log as a 500
        raise RequestError(400, "the client closed the connection before its body had arrived") from None
    if size > limit:
        raise too_large
    return b"".join(chunks)


def _make_app(lifespan: Any) -> FastAPI:
    options: dict[str, Any] = {
        "title": "gelato",
        "version": __version__,
        "summary": "Reshape robot trajectories from plain-language instructions.",
        "description": 'The HTTP service of `gelato serve`. Every error answers `{"error": "one '
        'sentence"}`. `POST /reshape` answers the OUT.json of `gelato reshape`, with status 200 '
        "whether or not every constraint was satisfied: read `success` and `complete`.",
        "lifespan": lifespan,
    }
    try:  # the Swagger UI assets ship inside fastapi-offline's wheel: /docs needs no CDN
        from fastapi_offline import FastAPIOffline
    except ImportError:
        return FastAPI(redoc_url=None, **options)
    app: FastAPI = FastAPIOffline(redoc_url=None, static_url="/docs-static", **options)
    return app


def create_app(
    config: ServeConfig | None = None,
    *,
    warmup: Callable[[], float] = warm_up,
    on_ready: Callable[[float | None, str | None], None] | None = None,
) -> FastAPI:
    """The FastAPI app of ``gelato serve``.

    Args:
        config: limits, concurrency and parser options (defaults when None).
        warmup: what loads the compiled kernels at start-up, returning its seconds (one small reshape).
        on_ready: called once the warm-up has finished, with its seconds (None when it failed) and
            the error sentence (None when it worked).
    """
    service = _Service(config or ServeConfig(), warmup, on_ready)
    cfg = service.config

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        service.start()
        try:
            yield
        finally:
            service.stop()

    app = _make_app(lifespan)
    app.state.service = service

    @app.exception_handler(StarletteHTTPException)
    async def http_error(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        where = f"{request.method} {request.url.path}"
        if exc.status_code == 404:
            return _error(404, f"no endpoint {where}; endpoints: {', '.join(ENDPOINTS)}")
        if exc.status_code == 405:
            routed = (exc.headers or {}).get("Allow", "")  # Starlette knows the route's methods
            allowed = [e for e in ENDPOINTS if e.split()[1] == request.url.path] or [
                f"{m.strip()} {request.url.path}" for m in routed.split(",") if m.strip()
            ]
            answer = _error(405, f"{where} is not allowed; this path answers {', '.join(allowed)}")
            answer.headers["Allow"] = routed or ", ".join(e.split()[0] for e in allowed)  # RFC 9110
            return answer
        return _error(exc.status_code, exc.detail)

    @app.exception_handler(RequestValidationError)
    async def option_error(request: Request, exc: RequestValidationError) -> JSONResponse:
        first = exc.errors()[0] if exc.errors() else {}
        where = ".".join(str(p) for p in first.get("loc", ()) if p != "query")
        return _error(422, f"the option {where!r}: {first.get('msg', 'invalid')}")

    @app.get("/health", summary="Readiness and load", responses=error_responses(503))
    async def health() -> JSONResponse:
        """200 once the kernels are warm (``ready``), 503 while they load; the pool, the limits."""
        ready = service.ready.is_set()
        body = {
            "status": "ready" if ready else "warming up",
            "ready": ready,
            "version": __version__,
            "warmup_s": service.warmup_s,
            "warmup_error": service.warmup_error,
            "backend": cfg.language.get("backend", "embedded"),
            "pool": asdict(service.pool.stats()),
            "process": {"pid": os.getpid(), "of": cfg.processes},  # the pool is this process's
            "limits": cfg.limits.to_dict(),
        }
        headers = None if ready else {"Retry-After": str(cfg.retry_after_s)}
        return JSONResponse(body, status_code=200 if ready else 503, headers=headers)

    @app.get("/schema", summary="The constraint records' JSON Schema (as `gelato schema` prints)")
    async def schema(
        item: Annotated[bool, Query(description='one record instead of {"constraints": [...]}')] = False,
    ) -> JSONResponse:
        return JSONResponse(service.schema(item))

    @app.post(
        "/parse",
        summary="An instruction -> constraints (as `gelato parse`)",
        openapi_extra=PARSE_BODY,
        responses={
            200: {"description": '{"constraints": [...], "unsupported": [...]}'},
            **error_responses(400, 408, 413, 422, 500, 502, 503, 504),
        },
    )
    async def parse(request: Request) -> Response:
        """Parse the body's ``instruction`` (or ``instructions``) against its scene; nothing is reshaped."""
        return await service.run(request, partial(parse_job, limits=cfg.limits, language=cfg.language))

    @app.post(
        "/reshape",
        summary="A sample -> OUT.json (as `gelato reshape`)",
        openapi_extra=RESHAPE_BODY,
        responses={
            200: {"description": "OUT.json; `success` / `complete` say whether everything was done"},
            **error_responses(400, 408, 413, 422, 500, 502, 503, 504),
        },
    )
    async def reshape(
        request: Request,
        agents: Annotated[
            str | None,
            Query(description="comma-separated agents (default all four)", max_length=200),
        ] = None,
        rounds: Annotated[int, Query(ge=1, le=20, description="rounds of agents and refinement")] = 3,
        robot: Annotated[
            str | None,
            Query(
                description="judge the result on this arm too (panda), placed by the sample's robot "
                "entry: reach, joint limits and the whole arm's clearance (as `gelato reshape --robot`)",
                max_length=40,
            ),
        ] = None,
    ) -> Response:
        """Reshape the body's trajectory from its instruction(s) or constraint list."""
        if not service.ready.is_set():
            return _error(
                503,
                "the server is still warming up its compiled kernels; retry in a few seconds",
                cfg.retry_after_s,
            )
        names = [a.strip() for a in agents.split(",") if a.strip()] if agents else None
        job = partial(
            reshape_job, limits=cfg.limits, language=cfg.language, agents=names, rounds=rounds, robot=robot
        )
        return await service.run(request, job)

    return app
