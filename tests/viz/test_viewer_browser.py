"""The web viewer in a real browser: headless Chromium (Debian's ``chromium``) driven by playwright.

Each test serves a real :class:`~gelato.session.Session` and works the page as a person would: types in
**Instruction** and presses Enter, clicks **Undo**, **Redo**, **Reset**, **Export** and the history, and
waits for the panel to say what happened; then it checks the session on the server side. Screenshots
go to ``$GELATO_TEST_ARTIFACTS`` (default: a pytest temporary folder). The browser helpers are those of
``benchmarks/viewer.py``, so the tests and the measurements drive the page the same way.
"""

from __future__ import annotations

import json
import os
import re
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gelato.demo import bottle_sample, demo_sample
from gelato.sample import sample_from_dict
from gelato.session import Session
from tests.benchmark_modules import load_benchmark

pytest.importorskip("viser", reason="the web viewer needs viser: pip install 'gelato[view]'")
sync_api = pytest.importorskip(
    "playwright.sync_api", reason="browser tests need playwright: pip install 'gelato[dev]'"
)
bench = load_benchmark("viewer")
CHROMIUM = bench.find_chromium()
if CHROMIUM is None:
    pytest.skip(
        "browser tests need Debian's chromium (scripts/setup-dev.sh installs it)", allow_module_level=True
    )

from gelato.viz.viewer import Viewer  # noqa: E402

pytestmark = pytest.mark.timeout(120)

#: generous: software WebGL on 2 loaded cores draws a frame in 0.1-0.5 s
WAIT_MS = 30_000


@pytest.fixture(scope="module")
def artifacts(tmp_path_factory: pytest.TempPathFactory) -> Path:
    given = os.environ.get("GELATO_TEST_ARTIFACTS")
    folder = Path(given) if given else tmp_path_factory.mktemp("viewer-screenshots")
    folder.mkdir(parents=True, exist_ok=True)
    return folder


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    """One headless Chromium for the module, on a fresh profile; closed at the end."""
    with sync_api.sync_playwright() as pw:
        context = bench.launch(pw, tmp_path_factory.mktemp("chromium-profile"), CHROMIUM)
        try:
            yield context
        finally:
            context.close()


def _text(page: Any) -> str:
    return str(page.evaluate("document.body.textContent"))


def _see(page: Any, needle: str, timeout_ms: float = WAIT_MS) -> None:
    bench.wait_shown(page, needle, timeout_ms)


def test_instruction_enter_undo_redo_reset_export(browser: Any, tmp_path: Path, artifacts: Path) -> None:
    session = Session.from_sample(demo_sample())
    save, export = tmp_path / "SESSION.json", tmp_path / "OUT.json"
    with Viewer(session, port=0, save_path=save, export_path=export) as viewer:
        page = bench.open_viewer(browser, viewer.url, WAIT_MS)
        assert "Shown: the original path" in _text(page)
        for name in ("Undo", "Redo", "Reset", "Export"):
            assert page.get_by_role("button", name=name, exact=True).count() == 1

        bench.enter(page, "move closer to the red bowl", "Shown: turn 0")
        assert session.current == 0 and len(session.turns) == 1
        assert not np.allclose(session.trajectory, session.original)
        text = _text(page)
        assert "done" in text and re.search(r"mean distance of the \d+ waypoints nearest", text)  # its check
        before = next(c for c in session.turns[0].checks if c["kind"] == "distance")["before"]
        assert f"{before:.3f} → " in text  # with its numbers: the mean distance before
        assert json.loads(save.read_text())["current"] == 0
        page.screenshot(path=str(artifacts / "viewer-turn0.png"))

        bench.enter(page, "slow down near the vase", "Shown: turn 1")
        assert session.current == 1 and session.turns[1].instruction == "slow down near the vase"

        bench.click(page, "Undo", "Shown: turn 0")
        assert session.current == 0 and session.can_redo
        bench.click(page, "Undo", "Shown: the original path")
        assert session.current == -1
        assert np.array_equal(session.trajectory, session.original)
        assert json.loads(save.read_text())["current"] == -1
        assert page.get_by_role("button", name="Undo", exact=True).is_disabled()

        bench.click(page, "Redo", "Shown: turn 0")
        assert session.current == 0
        bench.click(page, "Redo", "Shown: turn 1")
        assert session.current == 1
        page.screenshot(path=str(artifacts / "viewer-turn1.png"))

        bench.click(page, "Reset", "Shown: the original path")
        assert session.current == -1

        label = bench.history_button(session, 1)  # a click in the history shows that turn
        bench.click(page, label, "Shown: turn 1")
        assert session.current == 1

        bench.click(page, "Export", "exported turn 1")
        out = json.loads(export.read_text())
        assert np.allclose(out["trajectory"], session.trajectory)
        assert len(out["original"]) == len(session.original)
        assert {"checks", "safety", "constraints", "success", "session"} <= set(out)
        assert out["session"]["lineage"] == [0, 1]
        page.close()


def test_an_unknown_object_is_a_message_and_the_page_goes_on(browser: Any, artifacts: Path) -> None:
    session = Session.from_sample(demo_sample())
    with Viewer(session, port=0) as viewer:
        page = bench.open_viewer(browser, viewer.url, WAIT_MS)
        box = bench.instruction_box(page)
        box.fill("move closer to the piano")
        box.press("Enter")
        _see(page, "no object 'piano' in the scene")
        assert session.current == -1 and not session.turns
        page.screenshot(path=str(artifacts / "viewer-error.png"))
        bench.enter(page, "do a spiral", "can be done")  # nothing in it is supported: said, not done
        assert not session.turns
        bench.enter(page, "move closer to the red bowl", "Shown: turn 0")
        assert session.current == 0
        page.close()


def test_enter_right_after_typing_applies_the_whole_text(browser: Any) -> None:
    """viser 1.1's client may drop the last text update when Enter follows it within 50 ms; the
    viewer's page script holds such an Enter until the text has gone out."""
    session = Session.from_sample(demo_sample())
    with Viewer(session, port=0) as viewer:
        page = bench.open_viewer(browser, viewer.url, WAIT_MS)
        box = bench.instruction_box(page)
        for k, words in enumerate(("move closer to the red bowl", "slow down near the vase")):
            box.fill("x")  # sent at once: the throttle window opens
            box.fill(words)  # held back by the throttle...
            box.press("Enter")  # ...and Enter at once
            _see(page, f"Shown: turn {k}")
            assert session.turns[k].instruction == words
        page.close()


def test_the_page_answers_while_a_turn_computes(browser: Any, tmp_path: Path, artifacts: Path) -> None:
    """1,000 waypoints among 20 objects: while "go higher" computes, the page shows "working…", counts,
    and answers a click at once (refused: one thing at a time). The turn takes 0.2-3 s here, so the test
    holds it open until the click has been answered, rather than count on it being slow."""
    session = Session.from_sample(sample_from_dict(bench.big_sample()))
    export = tmp_path / "OUT.json"
    with Viewer(session, port=0, export_path=export) as viewer:
        page = bench.open_viewer(browser, viewer.url, 60_000)
        bench.enter(page, "move closer to the sphere 5", "Shown: turn 0", 90_000)
        release = threading.Event()
        say = session.say

        def held_say(text: str) -> Any:  # the viewer's worker thread computes the turn in here
            assert release.wait(60), "the test never released the turn"
            return say(text)

        session.say = held_say  # type: ignore[method-assign]
        box = bench.instruction_box(page)
        box.fill("go higher")
        box.press("Enter")
        bench.wait_busy(viewer)  # the server took it (the page may be mid-frame)
        page.get_by_role("button", name="Export", exact=True).click()
        _see(page, "Export was not done", 10_000)
        time.sleep(0.6)  # "working…" is updated every 0.25 s meanwhile
        text = _text(page)
        assert "working… “go higher”" in text  # the same message line, still counting
        page.screenshot(path=str(artifacts / "viewer-working.png"))
        assert viewer.busy and not export.exists()
        release.set()
        _see(page, "Shown: turn 1", 90_000)
        assert session.current == 1 and len(session.turns) == 2
        assert "was not done" not in _text(page)
        page.close()


def _slider_value(page: Any) -> float:
    return float(page.get_by_role("slider").first.get_attribute("aria-valuenow"))


def _canvas_pixels(page: Any) -> Any:
    from io import BytesIO

    from PIL import Image

    png = page.locator("canvas").first.screenshot()
    return np.asarray(Image.open(BytesIO(png)).convert("RGB"), dtype=np.int16)


def test_play_moves_the_arm_and_a_contact_is_highlighted(browser: Any, artifacts: Path) -> None:
    """``gelato view --robot panda`` on a Panda whose hand passes through a bottle: the page has the
    time slider and **Play**; Play runs the slider to the end of the motion and the arm moves on the
    canvas; at a contact's time the panel names the link, the object and the clearance."""
    session = Session.from_sample(bottle_sample(), robot="panda")
    with Viewer(session, port=0, robot="panda") as viewer:
        motion = viewer.arm.motion
        duration = motion.duration_s
        page = bench.open_viewer(browser, viewer.url, WAIT_MS)
        _see(page, "Arm: panda")
        play = page.get_by_role("button", name="Play", exact=True)
        assert play.count() == 1 and page.get_by_role("slider").count() == 1
        assert _slider_value(page) == 0.0 and "t = 0.00 s" in _text(page)
        time.sleep(1.0)  # let the first frames of the meshes settle
        still = _canvas_pixels(page)

        play.click()
        page.get_by_role("button", name="Pause", exact=True).wait_for(timeout=WAIT_MS)
        page.wait_for_function(
            "() => Number(document.querySelector('[role=slider]').getAttribute('aria-valuenow')) > 0.5",
            polling=50,
            timeout=WAIT_MS,
        )
        assert viewer.arm.playing  # the page's own slider updates did not stop the player
        _see(page, f"t = {duration:.2f} s", WAIT_MS)  # it ran to the end ...
        page.get_by_role("button", name="Play", exact=True).wait_for(timeout=WAIT_MS)  # ... and stopped
        assert _slider_value(page) == pytest.approx(duration, abs=0.01)
        assert not viewer.arm.playing
        time.sleep(1.0)
        moved = _canvas_pixels(page)
        changed = float(np.mean(np.any(np.abs(moved - still) > 24, axis=-1)))
        assert changed > 0.005, f"the canvas hardly changed ({changed:.2%} of its pixels)"

        hand = next(c for c in motion.contacts if c.link == "panda_hand")
        t_contact = float(motion.times_s[hand.waypoints[len(hand.waypoints) // 2]])
        box = page.locator(".mantine-NumberInput-input").first  # the slider's number field
        box.fill(f"{t_contact:.2f}")
        box.press("Enter")
        _see(page, "⚠ panda_hand ↔ red bottle, −")
        assert viewer.arm.time_s == pytest.approx(t_contact, abs=0.01)
        assert (
            tuple(viewer.arm._object_meshes["red bottle"][0].color)
            != viewer.arm._object_meshes["red bottle"][1]
        )
        time.sleep(1.5)  # the red solids and the bottle drawn
        page.screenshot(path=str(artifacts / "viewer-robot.png"))
        page.close()
