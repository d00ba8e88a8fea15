"""Random bodies and random damage to a good sample: always 200 or a 4xx with one sentence, never a 500.

Bounded: a fixed number of examples per property, the sample small, so the file takes seconds.
"""

from __future__ import annotations

import json
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gelato.demo import demo_sample
from tests.serve.conftest import assert_error, serving

_SETTINGS = settings(
    max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**6), 10**6)
    | st.integers(10**300, 10**320)  # past a float's range: refused as JSON is read
    | st.floats(allow_nan=False, allow_infinity=False, width=64)
    | st.text(max_size=20),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=12), inner, max_size=5),
    max_leaves=30,
)

_SAMPLE = json.loads(json.dumps(dict(demo_sample().raw)))
_SAMPLE["trajectory"] = _SAMPLE["trajectory"][::4]  # 10 waypoints: each example solves in milliseconds
_KEYS = ["objects", "trajectory", "instruction", "instructions", "constraints", "axes", "robot",
         "orientations_xyzw"]  # fmt: skip
_OBJECT_KEYS = ["name", "shape", "position", "quaternion_xyzw", "radius", "height", "size", "attributes",
                "x", "dimensions"]  # fmt: skip


def _check(response: Any) -> None:
    if response.status_code == 200:
        body = response.json()
        assert "constraints" in body and "unsupported" in body
        return
    assert 400 <= response.status_code < 500, response.text
    assert_error(response, response.status_code)


_client: Any = None


def _post(path: str, **kwargs: Any) -> Any:
    global _client
    if _client is None:
        _client = _serving.__enter__()
    return _client.post(path, **kwargs)


_serving = serving()


def teardown_module() -> None:
    if _client is not None:
        _serving.__exit__(None, None, None)


@_SETTINGS
@given(body=json_values)
def test_any_json_body(body: Any) -> None:
    for path in ("/reshape", "/parse"):
        _check(_post(path, json=body))


@_SETTINGS
@given(data=st.binary(max_size=200))
def test_any_bytes(data: bytes) -> None:
    _check(_post("/reshape", content=data, headers={"content-type": "application/json"}))


@_SETTINGS
@given(key=st.sampled_from(_KEYS), value=json_values)
def test_a_sample_with_one_entry_replaced(key: str, value: Any) -> None:
    body = {**_SAMPLE, key: value}
    if key == "constraints" and isinstance(value, list):
        body.pop("instruction")
    for path in ("/reshape", "/parse"):
        _check(_post(path, json=body))


@_SETTINGS
@given(
    index=st.integers(0, len(_SAMPLE["objects"]) - 1), key=st.sampled_from(_OBJECT_KEYS), value=json_values
)
def test_a_sample_with_one_object_field_replaced(index: int, key: str, value: Any) -> None:
    objects = [dict(o) for o in _SAMPLE["objects"]]
    objects[index][key] = value
    _check(_post("/reshape", json={**_SAMPLE, "objects": objects}))


@_SETTINGS
@given(
    row=st.integers(0, len(_SAMPLE["trajectory"]) - 1),
    column=st.integers(0, 3),
    value=st.floats(allow_nan=False, allow_infinity=False) | json_values,
)
def test_a_sample_with_one_waypoint_value_replaced(row: int, column: int, value: Any) -> None:
    trajectory = [list(r) for r in _SAMPLE["trajectory"]]
    trajectory[row][column] = value
    _check(_post("/reshape", json={**_SAMPLE, "trajectory": trajectory}))
