"""Tiny generated datasets shared by the evaluation tests (a few samples each, generated once)."""

from __future__ import annotations

from pathlib import Path

import pytest

from gelato.datasets import generate_dataset


@pytest.fixture(scope="session")
def ds1_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("ds1") / "ds1"
    generate_dataset("ds1", n=6, seed=3, out_dir=out, workers=1)
    return out


@pytest.fixture(scope="session")
def ds2_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("ds2") / "ds2"
    generate_dataset("ds2", n=3, seed=3, out_dir=out, workers=1)
    return out


@pytest.fixture(scope="session")
def ds2_mixed_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Four DS.2 samples: ``ds2-000003`` is built to be infeasible ("above" and "below" the same object),
    ``ds2-000000`` is feasible; both have two commands."""
    out = tmp_path_factory.mktemp("ds2mixed") / "ds2"
    generate_dataset("ds2", n=4, seed=6, out_dir=out, workers=1)
    return out


@pytest.fixture(scope="session")
def latte_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("latte") / "latte"
    generate_dataset("latte", n=40, seed=5, out_dir=out, workers=1)
    return out
