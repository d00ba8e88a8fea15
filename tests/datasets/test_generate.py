"""``gelato dataset generate``: files, schema of every line, determinism, splits, refusals, exit codes."""

from __future__ import annotations

import json
import multiprocessing
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gelato._pool import WorkerError
from gelato.cli.main import main
from gelato.constraints import parse_constraints
from gelato.datasets import GENERATORS, generate_dataset, load_dataset, split_counts
from gelato.datasets.household_dataset import HouseholdGenerator
from gelato.errors import InputError
from gelato.scene import scene_from_dict
from gelato.trajectory import trajectory_from_data

N = {"ds1": 40, "ds2": 30, "ds3": 30, "latte": 30}


@pytest.fixture(scope="module")
def generated(tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("datasets")
    return {kind: _generate(kind, root / kind) for kind in N}


def _generate(kind: str, out: Path, **kw) -> Path:
    generate_dataset(kind, kw.pop("n", N[kind]), kw.pop("seed", 3), out, **kw)
    return out


def _lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in (path / "samples.jsonl").read_text().splitlines()]


@pytest.mark.parametrize("kind", list(N))
def test_every_line_follows_the_schema(generated, kind):
    manifest = json.loads((generated[kind] / "manifest.json").read_text())
    samples = _lines(generated[kind])
    assert manifest["kind"] == kind and manifest["n"] == len(samples) == N[kind] and manifest["seed"] == 3
    assert manifest["counts"] == split_counts(len(samples))
    assert {s["split"] for s in samples} <= {"train", "val", "test"}
    assert {k: sum(s["split"] == k for s in samples) for k in ("train", "val", "test")} == manifest["counts"]
    assert [s["id"] for s in samples] == [f"{kind}-{i:06d}" for i in range(len(samples))]
    for s in samples:
        scene = scene_from_dict(s)
        trajectory_from_data(s)
        records = s["expected"]["constraints"]
        parse_constraints(records, target_names=scene.names)
        if kind == "ds2":
            assert "instruction" not in s and len(s["instructions"]) == len(records) >= 2
        else:
            assert isinstance(s["instruction"], str) and "instructions" not in s
        if kind == "latte":
            assert len(s["expected"]["trajectory"]) == len(s["trajectory"]) == 40
            assert s["expected"]["locality_radius"] == s["locality_radius"]
        if kind == "ds1":
            assert len(records) == 1 and records[0]["text"] == s["instruction"]
            assert set(s["expected"]) == {"constraints"}
        if kind in ("ds2", "ds3"):
            assert isinstance(s["expected"]["feasible"], bool)
            assert ("conflicts" in s["expected"]) == (not s["expected"]["feasible"])
    if kind == "latte":
        assert manifest["speed_shift"] == 0.3 and manifest["mode"] == "faithful"
        assert manifest["draws"] == N[kind] + manifest["dropped"]


def test_ds2_and_ds3_hold_the_same_contents(generated):
    for a, b in zip(_lines(generated["ds2"]), _lines(generated["ds3"]), strict=True):
        assert a["objects"] == b["objects"] and a["trajectory"] == b["trajectory"]
        strip = [{k: v for k, v in r.items() if k != "text"} for r in a["expected"]["constraints"]]
        assert strip == [{k: v for k, v in r.items() if k != "text"} for r in b["expected"]["constraints"]]
        for key in ("feasible", "conflicts"):
            assert a["expected"].get(key) == b["expected"].get(key)
        sentence = b["instruction"].lower()
        position = 0
        for record in b["expected"]["constraints"]:  # every clause, in order, inside the one sentence
            found = sentence.find(record["text"].lower(), position)
            assert found >= 0
            position = found + len(record["text"])
        for text, record in zip(a["instructions"], a["expected"]["constraints"], strict=True):
            assert record["text"] == text


@pytest.mark.parametrize("kind", ["ds1", "ds2", "latte"])
def test_same_seed_same_bytes_whatever_the_workers(generated, tmp_path, kind):
    again = _generate(kind, tmp_path / "again", workers=2)
    for name in ("manifest.json", "samples.jsonl"):
        assert (again / name).read_bytes() == (generated[kind] / name).read_bytes()
    other = _generate(kind, tmp_path / "other", seed=4)
    assert (other / "samples.jsonl").read_bytes() != (generated[kind] / "samples.jsonl").read_bytes()


@pytest.mark.timeout(360)
def test_cli_two_workers_finish_with_the_bytes_of_one(tmp_path):
    # issue #10: the pool once hung; here four blocks of 64 indices, in a subprocess with a time limit
    one = _generate("ds1", tmp_path / "one", n=200, seed=11, workers=1)
    command = ["dataset", "generate", "ds1", "--n", "200", "--seed", "11", "--out", str(tmp_path / "two")]
    done = subprocess.run(
        [sys.executable, "-m", "gelato.cli.main", *command, "--workers", "2"],
        capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    for name in ("manifest.json", "samples.jsonl"):
        assert (tmp_path / "two" / name).read_bytes() == (one / name).read_bytes()


class _DiesInWorker(HouseholdGenerator):
    """DS.1, except that drawing index 100 (the second block) ends the worker process drawing it."""

    def draw(self, seed, index):
        if index == 100 and multiprocessing.parent_process() is not None:
            os._exit(3)
        return super().draw(seed, index)


@pytest.mark.timeout(120)
def test_a_dead_worker_is_an_error_and_nothing_is_written(tmp_path, monkeypatch):
    monkeypatch.setitem(GENERATORS, "doomed", lambda fixed: _DiesInWorker("ds1"))
    died = r"^a worker process died \(exit status 3\) while drawing samples"
    with pytest.raises(WorkerError, match=died):
        generate_dataset("doomed", 200, 11, tmp_path / "d", workers=2)
    assert list((tmp_path / "d").iterdir()) == []


def test_fixed_mode_is_recorded(tmp_path):
    manifest = json.loads((_generate("latte", tmp_path / "f", n=5, fixed=True) / "manifest.json").read_text())
    assert manifest["mode"] == "fixed" and manifest["options"]["mode"] == "fixed"


def test_refuses_a_non_empty_folder_and_force_keeps_other_files(tmp_path):
    out = tmp_path / "d"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(InputError, match="not empty"):
        generate_dataset("ds1", 3, 0, out)
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
    generate_dataset("ds1", 3, 0, out, force=True)
    generate_dataset("ds1", 4, 1, out, force=True)
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "notes.txt", "samples.jsonl"]
    assert (out / "notes.txt").read_text() == "mine" and load_dataset(out).manifest["n"] == 4


def _run(argv, capsys) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    captured = capsys.readouterr()
    return int(exit_info.value.code or 0), captured.out, captured.err


def test_cli_generates_and_reports(tmp_path, capsys):
    code, out, _ = _run(
        ["dataset", "generate", "latte", "--n", "4", "--seed", "1", "--out", str(tmp_path / "l")], capsys
    )
    assert code == 0 and "wrote 4 latte samples" in out and "shifted by +0.3" in out
    code, out, _ = _run(["dataset", "info", str(tmp_path / "l")], capsys)
    assert code == 0 and json.loads(out)["samples"] == 4


@pytest.mark.parametrize(
    "args",
    [
        ["generate", "ds9", "--out", "{tmp}/a"],
        ["generate", "ds1", "--n", "0", "--out", "{tmp}/a"],
        ["generate", "ds1", "--n", "ten", "--out", "{tmp}/a"],
        ["generate", "ds1", "--seed", "-1", "--out", "{tmp}/a"],
        ["generate", "ds1", "--fixed", "--out", "{tmp}/a"],
        ["generate", "ds1", "--n", "2"],
        ["generate", "ds1", "--n", "2", "--out", "{tmp}/full"],
        ["generate", "ds1", "--n", "2", "--out", "{tmp}/full/x.txt"],
        ["info", "{tmp}/missing"],
    ],
)
def test_bad_arguments_exit_2_with_one_sentence(tmp_path, capsys, args):
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x.txt").write_text("x")
    code, out, err = _run(["dataset", *[a.format(tmp=tmp_path) for a in args]], capsys)
    assert code == 2 and out == ""
    first = err.splitlines()[0]
    assert first.startswith("gelato: ") and first.endswith(".") and "Traceback" not in err
    assert len(err.splitlines()) <= 2  # the sentence, and for usage errors a "Try --help" hint


def test_latte_speeds_shifted_in_files(generated):
    for s in _lines(generated["latte"]):
        v = np.array(s["trajectory"])[:, 3]
        # min-max scaled to [0, 0.6] after the shift; a flat profile (the smoothed walk is constant) is 0.3
        assert (v.min(), v.max()) in (
            (pytest.approx(0.0, abs=1e-6), pytest.approx(0.6, abs=1e-6)),
            (0.3, 0.3),
        )
