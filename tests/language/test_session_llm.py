"""A session with the LLM backend, against the replaying OpenAI-compatible server on 127.0.0.1.

No model runs: the server answers with recorded replies. What is tested is that a session passes its
language options to the parser, and that an LLM that answers garbage, or is down, is a message in the
session and not the end of it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from gelato.session import Session
from tests.language.conftest import KITCHEN, Reply
from tests.language.test_llm import _config


def _path(n: int = 30) -> list[list[float]]:
    return [[-0.5 + i / (n - 1), 0.05 + 0.2 * i / (n - 1), 1.0, 0.2] for i in range(n)]


def _session(server, tmp_path: Path) -> Session:
    sample = {**KITCHEN, "trajectory": _path()}
    return Session.from_sample(
        sample, backend="llm", llm_config=_config(server, tmp_path, retries=0, use_cache=False)
    )


def test_turns_are_parsed_by_the_llm_and_adjustments_are_not(llm_server, recorded, tmp_path):
    session = _session(llm_server, tmp_path)
    llm_server.queue(Reply(recorded["valid"]))
    turn = session.apply("stay away from the vase and slow down a bit near the mug")
    assert [c["target"] for c in turn.own_constraints] == ["vase", "white mug"]
    assert len(llm_server.requests) == 1
    more = session.apply("a bit more")  # the session's own words: no request
    assert more.kind == "more" and len(llm_server.requests) == 1
    assert more.parent == turn.index


def test_garbage_and_a_dead_server_are_messages_and_the_session_goes_on(llm_server, recorded, tmp_path):
    session = _session(llm_server, tmp_path)
    llm_server.queue(Reply(recorded["malformed"]))
    reply = session.say("stay away from the vase")
    assert reply.error and reply.kind == "error" and session.current == -1 and not session.turns
    assert "\n" not in reply.message
    llm_server.queue(Reply(status=503, content="overloaded"))
    reply = session.say("stay away from the vase")
    assert reply.error and session.current == -1
    llm_server.queue(Reply(recorded["valid"]))
    reply = session.say("stay away from the vase and slow down a bit near the mug")
    assert not reply.error and session.current == 0


def test_gelato_session_takes_the_llm_options(llm_server, recorded, tmp_path):
    sample = tmp_path / "sample.json"
    sample.write_text(json.dumps({**KITCHEN, "trajectory": _path()}))
    llm_server.queue(Reply(recorded["valid"]))
    env = {**os.environ, "COLUMNS": "160"}
    proc = subprocess.run(
        [sys.executable, "-m", "gelato", "session", str(sample), "--llm", "--llm-base-url",
         llm_server.base_url, "--llm-model", "recorded", "--llm-api-key", "k", "--no-cache",
         "--llm-retries", "0", "--save", str(tmp_path / "s.json")],
        input="stay away from the vase and slow down a bit near the mug\ngo left\n",
        capture_output=True, text=True, env=env, timeout=120, check=False,
    )  # fmt: skip
    assert "Traceback" not in proc.stderr
    turns = json.loads((tmp_path / "s.json").read_text())["turns"]
    assert [c["target"] for c in turns[0]["constraints"]] == ["vase", "white mug"]
    assert len(turns) == 1  # "go left" found no recorded answer (the server says 500): a message
    assert proc.stderr.count("\n") >= 1 and "!" in proc.stderr
