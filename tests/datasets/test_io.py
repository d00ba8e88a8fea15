"""Reading dataset folders: gelato's own and folders of OVITA-format samples."""

from __future__ import annotations

import json

import pytest

from gelato.datasets import generate_dataset, load_dataset
from gelato.errors import InputError

OVITA = {
    "trajectory": [[-0.3, -0.3, -0.3, 0.1], [0.0, 0.0, 0.0, 0.5], [0.3, 0.1, 0.0, 0.3]],
    "objects": [{"name": "cup", "x": 0.1, "y": 0.0, "z": 0.0}],
    "instruction": "walk slower near the cup",
    "constraints": "slow down within 0.2 of the cup",
}


def test_reads_a_generated_folder_lazily_and_by_split(tmp_path):
    generate_dataset("ds1", 10, 0, tmp_path / "d")
    manifest, samples = load_dataset(tmp_path / "d")
    assert manifest["kind"] == "ds1" and len(samples) == 10
    assert len(samples.split("test")) == sum(1 for _ in samples.split("test")) == manifest["counts"]["test"]
    assert [s["id"] for s in samples] == [s["id"] for s in samples]  # iterable again
    assert load_dataset(tmp_path / "d" / "manifest.json").manifest == manifest
    with pytest.raises(InputError, match="unknown split"):
        samples.split("dev")


def test_reads_an_ovita_folder(tmp_path):
    for i in range(3):
        (tmp_path / f"sample_{i}.json").write_text(json.dumps(OVITA))
    manifest, samples = load_dataset(tmp_path)
    assert manifest["kind"] == "ovita" and manifest["n"] == 3 and manifest["counts"] == {"test": 3}
    items = list(samples)
    assert [s["id"] for s in items] == ["sample_0", "sample_1", "sample_2"]
    assert items[0]["split"] == "test" and items[0]["expected"] == {"constraints": []}
    assert items[0]["constraints"] == OVITA["constraints"] and items[0]["trajectory"] == OVITA["trajectory"]


def test_refusals(tmp_path):
    with pytest.raises(InputError, match="no such dataset folder"):
        load_dataset(tmp_path / "nope")
    with pytest.raises(InputError, match="neither"):
        load_dataset(tmp_path)
    (tmp_path / "bad.json").write_text(json.dumps({"objects": []}))
    _, samples = load_dataset(tmp_path)
    with pytest.raises(InputError, match="missing trajectory, instruction"):
        list(samples)
    interrupted = tmp_path / "interrupted"
    interrupted.mkdir()
    (interrupted / "samples.jsonl").write_text("{}\n")
    with pytest.raises(InputError, match="interrupted"):
        load_dataset(interrupted)
    (interrupted / "manifest.json").write_text(json.dumps({"kind": "ds1"}))
    (interrupted / "samples.jsonl").write_text("{}\nnot json\n")
    with pytest.raises(InputError, match="line 2"):
        list(load_dataset(interrupted).samples)


def test_write_samples_round_trips(tmp_path):
    from gelato.datasets.io import prepare_output_dir, write_manifest, write_samples

    out = prepare_output_dir(tmp_path / "own")
    rows = [{"id": f"x-{i}", "split": "test", **OVITA, "expected": {"constraints": []}} for i in range(3)]
    assert write_samples(out, rows) == 3
    write_manifest(out, {"kind": "custom", "counts": {"test": 3}})
    manifest, samples = load_dataset(out)
    assert manifest["kind"] == "custom" and list(samples) == rows and len(samples) == 3
