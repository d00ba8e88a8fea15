"""`gelato reshape --llm` end to end against the replaying OpenAI-compatible server (no model runs)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gelato.cli.main import main
from tests.language.conftest import KITCHEN, Reply


def _sample(tmp_path: Path) -> Path:
    path = tmp_path / "sample.json"
    n = 30
    traj = [[-0.5 + i / (n - 1), 0.05 + 0.2 * i / (n - 1), 1.0, 0.2] for i in range(n)]
    path.write_text(
        json.dumps(
            {
                **KITCHEN,
                "trajectory": traj,
                "instruction": "stay away from the vase and slow down a bit near the mug",
            }
        )
    )
    return path


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        main(list(args))
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


def test_reshape_with_the_llm_backend(capsys, llm_server, recorded, tmp_path):
    llm_server.queue(Reply(recorded["valid"]))
    code, _, err = _run(
        capsys,
        "reshape",
        str(_sample(tmp_path)),
        "--out",
        str(tmp_path / "o.json"),
        "-q",
        "--llm",
        "--llm-base-url",
        llm_server.base_url,
        "--llm-model",
        "recorded",
        "--llm-cache-dir",
        str(tmp_path / "cache"),
        "--llm-retries",
        "0",
    )
    data = json.loads((tmp_path / "o.json").read_text())
    assert [c["target"] for c in data["constraints"]] == ["vase", "white mug"]
    assert code in (0, 3), err
    assert data["success"] == (code == 0)


def test_reshape_llm_down_is_exit_2_or_a_warned_fallback(capsys, recorded, tmp_path):
    args = [
        "reshape",
        str(_sample(tmp_path)),
        "--out",
        str(tmp_path / "o.json"),
        "-q",
        "--llm",
        "--llm-base-url",
        "http://127.0.0.1:9/v1",
        "--llm-model",
        "m",
        "--llm-api-key",
        "k",
        "--llm-retries",
        "0",
        "--llm-timeout",
        "2",
        "--no-cache",
    ]
    code, _, err = _run(capsys, *args)
    assert code == 2 and "cannot connect" in err and "Traceback" not in err
    assert not (tmp_path / "o.json").exists()
    code, _, err = _run(capsys, *args, "--fallback")
    assert code in (0, 3) and err.count("gelato: warning:") == 1
    assert (tmp_path / "o.json").exists()
