"""The web viewer's server without a browser: loopback only, one job at a time, save, export, the CLI.

The page itself is driven in a real browser by ``test_viewer_browser.py``; here the controls are
called from Python (``Viewer.submit`` / ``press`` / ``show`` are what the page's callbacks call).
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import threading
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from gelato.cli.main import main
from gelato.demo import demo_sample
from gelato.session import Session
from gelato.viz.viewer import Viewer

pytest.importorskip("viser", reason="the web viewer needs viser (pip install 'gelato[view]')")

TIMEOUT_S = 60.0


def _listening(port: int) -> list[str]:
    """Local addresses (hex, as in /proc/net/tcp*) of every socket listening on ``port``."""
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        path = Path(table)
        if not path.exists():
            continue
        for line in path.read_text().splitlines()[1:]:
            fields = line.split()
            address, hex_port = fields[1].split(":")
            if int(hex_port, 16) == port and fields[3] == "0A":  # 0A: LISTEN
                found.append(address)
    return found


@pytest.fixture()
def viewer(tmp_path: Path):
    session = Session.from_sample(demo_sample())
    with Viewer(session, port=0, save_path=tmp_path / "SESSION.json", export_path=tmp_path / "OUT.json") as v:
        yield v


def _wait(v: Viewer) -> None:
    assert v.wait_idle(TIMEOUT_S), "the viewer's job did not finish"


@pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="reads Linux's /proc/net/tcp")
def test_listens_on_loopback_only_and_stops_cleanly() -> None:
    before = {t.name for t in threading.enumerate()}
    v = Viewer(Session.from_sample(demo_sample()), port=0).start()
    port = int(v.url.rsplit(":", 1)[1])
    assert v.url == f"http://127.0.0.1:{port}"
    assert _listening(port) == ["0100007F"]  # 127.0.0.1, and no IPv6 socket
    with urllib.request.urlopen(v.url, timeout=10) as page:  # the client ships in viser's wheel
        assert page.status == 200 and b"<html" in page.read().lower()
    v.stop()
    assert _listening(port) == []
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(
        t.name.startswith("gelato-viewer") for t in threading.enumerate()
    ):
        time.sleep(0.05)
    left = {t.name for t in threading.enumerate()} - before
    assert not [n for n in left if n.startswith("gelato-viewer")], left


def test_turns_undo_redo_reset_save_and_export(viewer: Viewer, tmp_path: Path) -> None:
    session = viewer.session
    assert viewer.submit("move closer to the red bowl")
    _wait(viewer)
    assert session.current == 0 and len(session.turns) == 1
    assert not np.allclose(session.trajectory, session.original)
    saved = json.loads((tmp_path / "SESSION.json").read_text())
    assert saved["current"] == 0 and saved["turns"][0]["instruction"] == "move closer to the red bowl"

    assert viewer.press("Undo")
    _wait(viewer)
    assert session.current == -1
    assert json.loads((tmp_path / "SESSION.json").read_text())["current"] == -1
    assert viewer.press("Redo")
    _wait(viewer)
    assert session.current == 0
    assert viewer.press("Reset")
    _wait(viewer)
    assert session.current == -1
    assert viewer.show(0)
    _wait(viewer)
    assert session.current == 0

    assert viewer.press("Export")
    _wait(viewer)
    out = json.loads((tmp_path / "OUT.json").read_text())
    assert len(out["trajectory"]) == len(session.original)
    assert np.allclose(out["trajectory"], session.trajectory)
    assert out["success"] is True and out["checks"] and all(c["passed"] for c in out["checks"])
    assert "exported turn 0" in viewer._message_md.content


def test_one_job_at_a_time(viewer: Viewer) -> None:
    assert viewer.submit("move closer to the red bowl")
    assert not viewer.submit("go higher")  # refused at once: the first one is still computing
    assert "was not done" in viewer._message_md.content
    assert "working…" in viewer._message_md.content
    _wait(viewer)
    assert [t.instruction for t in viewer.session.turns] == ["move closer to the red bowl"]
    assert "was not done" not in viewer._message_md.content
    assert viewer.submit("go higher")
    _wait(viewer)
    assert len(viewer.session.turns) == 2


def test_a_bad_instruction_is_a_message_and_the_session_goes_on(viewer: Viewer) -> None:
    assert viewer.submit("move closer to the piano")
    _wait(viewer)
    assert "no object 'piano'" in viewer._message_md.content
    assert viewer.session.current == -1 and not viewer.session.turns
    assert viewer.press("Undo")  # nothing to undo: a message too
    _wait(viewer)
    assert "nothing to undo" in viewer._message_md.content
    assert viewer.submit("move closer to the red bowl")
    _wait(viewer)
    assert viewer.session.current == 0
    with pytest.raises(ValueError, match="Undo, Redo, Reset, Export"):
        viewer.press("Launch")


def test_an_export_that_cannot_be_written_is_a_message(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    with Viewer(Session.from_sample(demo_sample()), port=0, export_path=blocker / "OUT.json") as v:
        assert v.press("Export")
        _wait(v)
        assert "could not write" in v._message_md.content


def _demo_file(tmp_path: Path) -> Path:
    path = tmp_path / "demo.json"
    path.write_text(json.dumps(demo_sample().raw))
    return path


def test_cli_serves_until_ctrl_c_and_saves(tmp_path: Path) -> None:
    sample, save = _demo_file(tmp_path), tmp_path / "SESSION.json"
    command = [sys.executable, "-X", "faulthandler", "-m", "gelato.cli.main", "view", str(sample)]
    proc = subprocess.Popen(
        [*command, "--port", "0", "--save", str(save)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()  # "gelato view: http://127.0.0.1:PORT — ..."
        assert "http://127.0.0.1:" in line, line + proc.stderr.read() if proc.stderr else line
        url = line.split()[2]
        with urllib.request.urlopen(url, timeout=10) as page:
            assert page.status == 200
        proc.send_signal(signal.SIGINT)
        try:
            out, err = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:  # once on CI (not reproduced): say where every thread was
            proc.send_signal(signal.SIGABRT)
            _, stacks = proc.communicate(timeout=10)
            stuck = f"the viewer did not stop within 60 s of Ctrl-C; its threads:\n{stacks}"
            raise AssertionError(stuck) from None
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, err
    assert "stopped" in out and not err.strip()
    assert json.loads(save.read_text())["current"] == -1


def test_cli_bad_sample_is_one_sentence_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": [')
    for path, words in ((tmp_path / "nope.json", "no such file"), (bad, "malformed JSON")):
        with pytest.raises(SystemExit) as info:
            main(["view", str(path)])
        assert info.value.code == 2
        err = capsys.readouterr().err
        assert words in err and err.strip().count("\n") == 0, err
