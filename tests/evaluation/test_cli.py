"""``gelato eval`` as a user runs it: files written, exit statuses, OVITA folders."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gelato.cli.main import main


def _eval(*args: str) -> int:
    with pytest.raises(SystemExit) as info:
        main(["eval", *args])
    return int(info.value.code or 0)


def test_eval_writes_the_report(ds1_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "report"
    code = _eval(str(ds1_dir), "--out", str(out), "--limit", "2", "--workers", "1",
                 "--methods", "parser,gelato,copy", "--no-figures")  # fmt: skip
    assert code == 0
    assert (out / "report.md").is_file() and (out / "results.csv").is_file()
    captured = capsys.readouterr()
    assert "wrote" in captured.out and "samples/s" in captured.err
    lines = (out / "results.csv").read_text(encoding="utf-8").splitlines()
    assert len(lines) == 1 + 2 * 3


def test_usage_errors_exit_2(ds1_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert _eval(str(ds1_dir), "--out", str(tmp_path / "r"), "--methods", "gelato,magic") == 2
    assert "unknown method 'magic'" in capsys.readouterr().err
    assert _eval(str(tmp_path / "missing"), "--out", str(tmp_path / "r")) == 2
    assert "no such dataset folder" in capsys.readouterr().err
    assert _eval(str(ds1_dir), "--out", str(ds1_dir)) == 2
    assert (
        _eval(str(ds1_dir), "--out", str(tmp_path / "r"), "--split", "train", "--methods", "copy", "-q") == 0
    )


def test_ovita_folder_is_judged_on_the_parsed_constraints(tmp_path: Path) -> None:
    folder = tmp_path / "ovita"
    folder.mkdir()
    traj = [[-0.3 + 0.015 * i, 0.0, 0.0, 0.3] for i in range(40)]
    for i, text in enumerate(["go closer to the mug", "slow down near the mug"]):
        sample = {"trajectory": traj, "objects": [{"name": "mug", "x": 0.0, "y": 0.12, "z": 0.0}],
                  "instruction": text, "constraints": "free text"}  # fmt: skip
        (folder / f"s{i}.json").write_text(json.dumps(sample), encoding="utf-8")
    out = tmp_path / "r"
    assert _eval(str(folder), "--out", str(out), "--workers", "1", "-q", "--methods", "gelato,copy") == 0
    text = (out / "results.csv").read_text(encoding="utf-8")
    assert text.count(",parsed,") == 4 and "s0" in text and "s1" in text
