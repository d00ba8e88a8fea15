"""What one request may ask of the server, and the errors that say which limit it crossed.

Every limit is checked before any work starts, on counts that are cheap to take from the parsed body
(list lengths, string lengths), so a request over a limit costs the server no solve. The body size is
enforced while the body is read: past it nothing more is kept, and the rest is read only to be discarded
(up to :data:`gelato.serve.app.DRAIN_BYTES`), so that a client still sending gets its 413.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any, TypeGuard

import numpy as np

from gelato.errors import GelatoError

__all__ = ["Limits", "RequestError", "check_limits", "decode_json"]


class RequestError(GelatoError):
    """A request the server refuses, with the HTTP status that says why.

    Attributes:
        status: the HTTP status code (400 malformed, 408 too slow to arrive, 413 too large, 422 over a
            limit or invalid, 503 busy or warming up, 504 over time).
        retry_after_s: seconds for a ``Retry-After`` header (503 only), or None.
    """

    def __init__(self, status: int, message: str, retry_after_s: int | None = None) -> None:
        super().__init__(message)
        self.status = status
        self.retry_after_s = retry_after_s


@dataclass(frozen=True)
class Limits:
    """The most one request may ask for; each field is a command-line option of ``gelato serve``.

    Attributes:
        max_body_bytes: bytes of the request body (413 past it). The default holds a 10,000-waypoint
            sample written with full float precision (about 90 bytes a waypoint) several times over.
        max_waypoints: rows of ``trajectory`` (422 past it); a solve grows about linearly in them
            (~0.15 s for 1,000 waypoints on this machine).
        max_objects: entries of ``objects`` (422 past it).
        max_instruction_chars: characters of ``instruction`` plus those of every ``instructions``
            entry (422 past it).
        max_constraints: entries of a ``constraints`` list given instead of an instruction (422 past it).
        max_coordinate_m: the largest ``|x|``, ``|y|``, ``|z|`` of a waypoint or an object's position,
            and the largest dimension of an object (radius, height, size), metres (422 past it).
        max_path_length_m: the trajectory's length, the sum of its segments, metres (422 past it). The
            safety check samples every segment each 5 mm, so a solve grows with the path's length as
            much as with its waypoints (a single 10 km segment takes ~15 s; 100 m about 0.3 s).
        timeout_s: seconds from a request's arrival to its answer, the wait for a free worker
            included (504 past it; the body must have arrived by then too, else 408).
    """

    max_body_bytes: int = 4 * 1024 * 1024
    max_waypoints: int = 10_000
    max_objects: int = 256
    max_instruction_chars: int = 2_000
    max_constraints: int = 64
    max_coordinate_m: float = 1_000.0
    max_path_length_m: float = 100.0
    timeout_s: float = 30.0

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if not value > 0:
                raise GelatoError(f"the server limit {name} must be positive, got {value}")

    def to_dict(self) -> dict[str, Any]:
        """The limits as JSON (``GET /health`` shows them)."""
        return asdict(self)


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number JSON allows")


def _parse_int(text: str) -> int:
    # an integer of more than 308 digits is no 64-bit float; refused here, before any reader converts it
    digits = len(text.lstrip("-"))
    if digits > 308:
        raise RequestError(422, f"a number of {digits} digits is too large for a 64-bit float")
    return int(text)


def decode_json(body: bytes) -> Any:
    """Parse a request body as JSON; raise a 400 :class:`RequestError` saying what is wrong with it.

    ``NaN`` and ``Infinity`` literals (which Python's json accepts by default) are malformed here, as
    they are in the files the command line reads.
    """
    if not body.strip():
        raise RequestError(400, "the request body is empty; send a sample as a JSON object")
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError:
        raise RequestError(400, "the request body is not UTF-8 text; send JSON") from None
    try:
        return json.loads(text, parse_constant=_reject_constant, parse_int=_parse_int)
    except json.JSONDecodeError as exc:
        raise RequestError(
            400, f"malformed JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}"
        ) from None
    except RecursionError:
        raise RequestError(400, "the JSON of the request body is nested too deeply") from None
    except ValueError as exc:  # a NaN / Infinity literal, an integer of too many digits
        raise RequestError(400, f"malformed JSON: {exc}") from None


def check_limits(data: Any, limits: Limits) -> Mapping[str, Any]:
    """Check a parsed body against ``limits``; return it as a mapping.

    Entries of the wrong type are left to the sample reader, whose message says what would be valid.

    Raises:
        RequestError: 422 when the body is not a JSON object or asks for more than a limit allows.
    """
    if not isinstance(data, Mapping):
        raise RequestError(
            422,
            f"the request body must be a JSON object with 'objects' and 'trajectory', not a "
            f"{_json_kind(data)}",
        )
    checks = (
        ("trajectory", "the trajectory", limits.max_waypoints, "waypoints"),
        ("objects", "the scene", limits.max_objects, "objects"),
        ("constraints", "the constraint list", limits.max_constraints, "constraints"),
    )
    for key, what, limit, unit in checks:
        items = data.get(key)
        if isinstance(items, list) and len(items) > limit:
            raise RequestError(422, f"{what} has {len(items)} {unit}; this server takes at most {limit}")
    _check_extent(data, limits)
    texts: list[Any] = [data.get("instruction")]
    if isinstance(data.get("instructions"), list):
        texts.extend(data["instructions"])
    chars = sum(len(t) for t in texts if isinstance(t, str))
    if chars > limits.max_instruction_chars:
        raise RequestError(
            422,
            f"the instruction has {chars} characters; this server takes at most "
            f"{limits.max_instruction_chars}",
        )
    return data


def _is_number(value: Any) -> TypeGuard[float]:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _check_extent(data: Mapping[str, Any], limits: Limits) -> None:
    """Coordinates, object sizes and path length within the limits.

    Entries that are not numbers are left to the sample reader, whose message says what is wrong.
    (Integers too large for a float never get here: :func:`decode_json` refuses them.)
    """
    xyz = _trajectory_xyz(data.get("trajectory"))
    values: list[float] = [float(np.abs(xyz).max())] if xyz is not None and xyz.size else []
    objects = data.get("objects")
    for raw in objects if isinstance(objects, list) else []:
        if not isinstance(raw, Mapping):
            continue
        position = raw.get("position", [raw.get(k) for k in "xyz"])
        size, dimensions = raw.get("size"), raw.get("dimensions")
        for entry in (
            position[:3] if isinstance(position, list) else [],
            [raw.get("radius"), raw.get("height")],
            size if isinstance(size, list) else [],
            dimensions if isinstance(dimensions, list) else [],
        ):
            values.extend(abs(v) for v in entry if _is_number(v))
    largest = max(values, default=0.0)
    if largest > limits.max_coordinate_m:
        raise RequestError(
            422,
            f"a coordinate or an object's size is {largest:.6g} m; this server takes at most "
            f"{limits.max_coordinate_m:g} m (metres, in the robot's frame)",
        )
    if xyz is not None and len(xyz) >= 2:
        length = float(np.linalg.norm(np.diff(xyz, axis=0), axis=1).sum())
        if length > limits.max_path_length_m:
            raise RequestError(
                422,
                f"the trajectory is {length:.6g} m long; this server takes paths of at most "
                f"{limits.max_path_length_m:g} m",
            )


def _trajectory_xyz(rows: Any) -> np.ndarray | None:
    """``(N, 3)`` positions of well-formed trajectory rows, or None (the reader says what is wrong)."""
    if not isinstance(rows, list) or not rows:
        return None
    try:
        array = np.asarray(rows, dtype=np.float64)
    except (TypeError, ValueError):  # ragged rows, words, nested lists
        return None
    return array[:, :3] if array.ndim == 2 and array.shape[1] >= 3 else None


def _json_kind(value: Any) -> str:
    kinds = {list: "list", str: "string", bool: "boolean", int: "number", float: "number"}
    return "null" if value is None else kinds.get(type(value), type(value).__name__)
