"""``gelato eval --workers 2`` run as a user runs it, in a subprocess (issue #10, item 5).

Two workers finish, with the rows of one worker; a worker killed mid-run ends the command with one
sentence and exit status 2, leaving no process behind. Every run has a time limit, so a hang fails.
"""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gelato.cli.main import main
from gelato.datasets import generate_dataset

from .processes import descendants, gone, needs_proc, parent_of

TIMEOUT_S = 300
TIME_COLUMNS = ("elapsed_s",)  #: the only results.csv column that depends on the run


def _gelato(*args: str) -> list[str]:
    return [sys.executable, "-m", "gelato.cli.main", *args]


@pytest.fixture(scope="module")
def ds1_40(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("ds1-seed11") / "ds1"
    generate_dataset("ds1", n=40, seed=11, out_dir=out, workers=1)
    return out


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert rows and all(c in rows[0] for c in TIME_COLUMNS)
    return [{k: v for k, v in row.items() if k not in TIME_COLUMNS} for row in rows]


@pytest.mark.timeout(TIMEOUT_S + 60)
def test_two_workers_finish_with_the_rows_of_one(ds1_40: Path, tmp_path: Path) -> None:
    with pytest.raises(SystemExit) as info:
        main(["eval", str(ds1_40), "--out", str(tmp_path / "one"), "--workers", "1", "-q", "--no-figures"])
    assert info.value.code in (0, None)
    done = subprocess.run(
        _gelato("eval", str(ds1_40), "--out", str(tmp_path / "two"), "--workers", "2", "-q", "--no-figures"),
        capture_output=True, text=True, timeout=TIMEOUT_S, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert _rows(tmp_path / "two" / "results.csv") == _rows(tmp_path / "one" / "results.csv")


@needs_proc
@pytest.mark.timeout(TIMEOUT_S + 60)
def test_a_killed_worker_is_one_sentence_and_exit_2(ds1_40: Path, tmp_path: Path) -> None:
    out = tmp_path / "report"
    command = _gelato("eval", str(ds1_40), "--out", str(out), "--workers", "2", "-q", "--no-figures")
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    victim, seen = None, set()
    try:
        deadline = time.monotonic() + TIMEOUT_S
        while victim is None and proc.poll() is None and time.monotonic() < deadline:
            seen |= descendants(proc.pid)
            # a worker is forked by the fork server, so it is a grandchild of the command
            workers = [pid for pid in seen if parent_of(pid) not in (None, proc.pid)]
            if workers:
                victim = min(workers)
                os.kill(victim, signal.SIGKILL)
            time.sleep(0.02)
        _, err = proc.communicate(timeout=TIMEOUT_S)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert victim is not None, "no worker process appeared"
    assert proc.returncode == 2, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("gelato: a worker process died (killed by SIGKILL") and last.endswith(
        "while evaluating samples; rerun with --workers 1 to do the work in this process."
    )
    assert not (out / "results.csv").exists()
    assert gone(seen)  # the other worker, the fork server and the resource tracker too
