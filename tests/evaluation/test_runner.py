"""Running methods over samples: rows per method, same results in a pool, bad samples do not stop a run."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from gelato._pool import WorkerError
from gelato.agents import AGENTS
from gelato.datasets import load_dataset
from gelato.errors import ValidationError
from gelato.evaluation import EvalSettings, check_methods, evaluate_one, evaluate_samples

METHODS = ("parser", "gelato", "agents", "once", "extract", "copy")
_RESULT_KEYS = ("method", "agent", "success", "success_r1", "success_r3", "deviation_rms", "penetrates")


def test_rows_per_sample_and_round_columns(ds1_dir: Path) -> None:
    _, samples = load_dataset(ds1_dir)
    items = list(samples)[:3]
    run = evaluate_samples(items, EvalSettings(methods=METHODS, kind="ds1"), workers=1)
    assert run.n_samples == 3 and len(run.rows) == 3 * (len(METHODS) - 1 + len(AGENTS))
    for row in run.rows:
        if row["method"] in ("gelato", "agent") and row["ok"]:
            r = [row[f"success_r{k}"] for k in (1, 2, 3)]
            assert r == sorted(r) or row["method"] == "agent"  # the system's curve never falls
            assert row["success"] == r[-1]
        if row["method"] == "copy":
            assert row["deviation_rms"] == 0.0 and row["elapsed_s"] == 0.0
    ids = [r["id"] for r in run.rows]
    assert ids == sorted(ids)  # sample order kept


def test_a_pool_gives_the_same_results(ds1_dir: Path) -> None:
    _, samples = load_dataset(ds1_dir)
    items = list(samples)
    settings = EvalSettings(methods=("parser", "gelato", "extract", "copy"), kind="ds1")
    one = evaluate_samples(items, settings, workers=1)
    two = evaluate_samples(items, settings, workers=2, chunk_size=2)
    assert two.workers == 2
    pick = [[r.get(k) for k in _RESULT_KEYS] for r in one.rows]
    assert pick == [[r.get(k) for k in _RESULT_KEYS] for r in two.rows]


class _DiesWhenUnpickled:
    """A sample field that ends the worker process receiving it (``os._exit(3)`` as it is unpickled)."""

    def __reduce__(self) -> tuple[object, tuple[int]]:
        return os._exit, (3,)


@pytest.mark.timeout(120)
def test_a_dead_worker_is_an_error_not_a_hang(ds1_dir: Path) -> None:
    _, samples = load_dataset(ds1_dir)
    items = list(samples)
    items[-1] = dict(items[-1], trajectory=_DiesWhenUnpickled())  # the parent's warm-up runs items[0]
    settings = EvalSettings(methods=("copy",), kind="ds1")
    died = r"^a worker process died \(exit status 3\) while evaluating samples"
    with pytest.raises(WorkerError, match=died):
        evaluate_samples(items, settings, workers=2, chunk_size=2)


def test_bad_samples_become_error_rows(ds1_dir: Path) -> None:
    _, samples = load_dataset(ds1_dir)
    good = next(iter(samples))
    settings = EvalSettings(methods=("gelato", "copy"), kind="ds1")
    broken = dict(good, trajectory="not a list")
    rows = evaluate_one(broken, settings)
    assert [r["method"] for r in rows] == ["gelato", "copy"]
    assert all(not r["ok"] and r["error"].startswith("bad sample") for r in rows)
    ghost = dict(
        good, expected={"constraints": [{"type": "distance", "direction": "closer", "target": "piano"}]}
    )
    rows = evaluate_one(ghost, settings)
    assert len(rows) == 2 and all(not r["ok"] and "piano" in r["error"] for r in rows)
    settings = EvalSettings(methods=("latte", "copy"), kind="ds1")  # a method that cannot run here
    rows = evaluate_one(good, settings)
    assert not rows[0]["ok"] and "locality_radius" in rows[0]["error"] and rows[1]["ok"]


def test_unknown_methods_list_the_valid_ones() -> None:
    assert check_methods(["copy", " Gelato ", "copy"]) == ("copy", "gelato")
    with pytest.raises(ValidationError, match="methods: parser, gelato"):
        check_methods(["magic"])
