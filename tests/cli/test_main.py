"""The console script: help, version, usage errors and exit statuses."""

from __future__ import annotations

import subprocess
import sys

import pytest

from gelato import __version__
from gelato.cli.main import main


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "gelato.cli.main", *args], capture_output=True, text=True, timeout=120
    )


def test_help_and_version() -> None:
    r = run("--help")
    assert r.returncode == 0 and "Commands" in r.stdout and "schema" in r.stdout
    r = run("--version")
    assert r.returncode == 0 and __version__ in r.stdout


def test_unknown_command_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["no-such-command"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "No such command" in err and "Traceback" not in err


def test_schema_command_prints_valid_json(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    with pytest.raises(SystemExit) as info:
        main(["schema"])
    assert info.value.code == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["required"] == ["constraints"]
