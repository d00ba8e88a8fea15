"""The web viewer in a real browser: Enter to the updated path (goal <= 300 ms), and a big scene stays live.

Headless Chromium (Debian's ``chromium``, driven by playwright, WebGL in software: SwiftShader) opens
``gelato view``'s page. Times are taken inside the page (``performance.now()``): from the Enter key
(or the click) to the first animation frame whose panel shows the new turn. The client applies each
update's path and panel text in one batch (the viewer sends them in one ``atomic()`` group, path
first), so that frame is the one that draws the new path.

1. The demo scene (``gelato.demo.demo_sample()``, 40 waypoints, 8 objects), after warm-up turns:
   median and 95th percentile over 10 turns, against two baselines measured in the same run on the
   same words: ``Session.apply`` alone (the solve, no page), and a round trip through the page that
   solves nothing (a click in the history: the path is redrawn, the panel rewritten).
2. A path of 1,000 waypoints among 20 objects: the turn time, and while each turn computes, the
   page's round trip for a click (refused with a message: one thing at a time) and the largest gap
   between the "working… 1.2 s" updates the server sends every 0.25 s — both show whether the
   websocket loop keeps answering while the solver holds the GIL.

The numbers include software rendering on the CPU (the 2 cores the solver also uses); a browser with
a GPU draws each frame in a fraction of that.

Run: python benchmarks/viewer.py [--turns 10] [--big-turns 3]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

#: the flags the headless browser needs here: new headless mode, no sandbox (root in a container),
#: WebGL through SwiftShader, and nothing that reaches the network.
CHROMIUM_ARGS = (
    "--headless=new",
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-default-apps",
    "--no-first-run",
    "--disable-quic",
)
VIEWPORT = {"width": 1280, "height": 720}

#: the words of the demo turns: each one reshapes the path shown (a chain of holds builds up)
DEMO_TURNS = (
    "move closer to the red bowl",
    "go a bit higher",
    "slow down near the vase",
    "a bit more",
    "stay away from the wine glass",
    "move a little to the left",
    "less",
    "go lower near the book",
    "speed up near the toy airplane",
    "move closer to the blue bowl",
    "a bit more",
    "go a bit higher",
)

#: the turns through the page before the timed ones
WARM_UP = ("go higher", "a bit more")

# In-page hooks (capture phase, before the page's own listeners; the page's clock): when the last
# Enter and the last pointer press happened, and when each new "working… (1.2 s)" value arrived.
_HOOKS_JS = """
() => {
  if (window.__gelatoBench) return;
  const bench = window.__gelatoBench = {enter: 0, press: 0, ticks: [], firstShown: {}};
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') bench.enter = performance.now();
  }, true);
  document.addEventListener('pointerdown', () => { bench.press = performance.now(); }, true);
  let last = '';
  new MutationObserver(() => {
    // viser's notice that WebGL runs in software: true here, and in the way of the screenshots
    for (const n of document.querySelectorAll('.mantine-Notification-root')) {
      if (n.textContent.includes('Software WebGL')) n.style.display = 'none';
    }
    const turn = document.body.textContent.match(/Shown: turn ([0-9]+)/);
    if (turn && !(turn[1] in bench.firstShown)) {  // the frame after the text came, as wait_shown
      bench.firstShown[turn[1]] = null;
      requestAnimationFrame(() => { bench.firstShown[turn[1]] = performance.now(); });
    }
    const m = document.body.textContent.match(/working… .*?\\(([0-9.]+) s\\)/);
    const value = m ? m[1] : '';
    if (value && value !== last) bench.ticks.push(performance.now());
    last = value;
  }).observe(document.body, {subtree: true, childList: true, characterData: true});
}
"""
# Polled on every animation frame: the frame's time once the page's text holds the needle.
_SHOWN_JS = "(needle) => document.body.textContent.includes(needle) ? performance.now() : false"
# The same once a refusal of ``button`` with another time than ``previous`` is on the page.
_REFUSED_JS = r"""
([button, previous]) => {
  const m = document.body.textContent.match(new RegExp(button + ' was not done \\(at ([0-9.]+) s\\)'));
  return m && m[1] !== previous ? performance.now() : false;
}
"""
_REFUSED_AT_JS = r"""
(button) => document.body.textContent
  .match(new RegExp(button + ' was not done \\(at ([0-9.]+) s\\)'))?.[1] ?? ''
"""


def find_chromium() -> str | None:
    """The system Chromium (``GELATO_CHROMIUM`` overrides), or None."""
    for candidate in (os.environ.get("GELATO_CHROMIUM"), "chromium", "chromium-browser"):
        if candidate and (
            path := shutil.which(candidate) or (candidate if Path(candidate).is_file() else None)
        ):
            return path
    return None


def launch(playwright: Any, profile_dir: str | Path, executable: str | None = None) -> Any:
    """A headless Chromium context on a fresh profile (``launch_persistent_context``)."""
    executable = executable or find_chromium()
    if executable is None:
        raise RuntimeError("no chromium found; install Debian's 'chromium' (scripts/setup-dev.sh does)")
    return playwright.chromium.launch_persistent_context(
        str(profile_dir),
        executable_path=executable,
        headless=True,
        args=list(CHROMIUM_ARGS),
        viewport=VIEWPORT,
    )


def open_viewer(context: Any, url: str, timeout_ms: float = 30_000) -> Any:
    """A page on the viewer, loaded (the panel drawn), timing hooks installed, viser's notice hidden."""
    page = context.new_page()
    page.set_default_timeout(timeout_ms)
    page.goto(url)
    page.wait_for_function(_SHOWN_JS, arg="Shown:", polling=100)
    page.evaluate(_HOOKS_JS)
    return page


def instruction_box(page: Any) -> Any:
    """The **Instruction** text input (inside the panel's only form)."""
    return page.locator("form", has_text="Instruction").locator("input").first


def wait_shown(page: Any, needle: str, timeout_ms: float = 30_000) -> float:
    """Wait for the first frame whose page text holds ``needle``; that frame's time (page clock, ms)."""
    handle = page.wait_for_function(_SHOWN_JS, arg=needle, polling="raf", timeout=timeout_ms)
    return float(handle.json_value())


def enter(page: Any, text: str, needle: str, timeout_ms: float = 30_000, pause_s: float = 0.15) -> float:
    """Type ``text`` in **Instruction**, press Enter ``pause_s`` later (as a person does after the last
    key; an Enter sooner than 70 ms waits for the text to reach the server first), wait for ``needle``;
    ms from Enter to that frame."""
    box = instruction_box(page)
    box.fill(text)
    time.sleep(pause_s)
    box.press("Enter")
    shown = wait_shown(page, needle, timeout_ms)
    return shown - float(page.evaluate("window.__gelatoBench.enter"))


def click(page: Any, button: str, needle: str, timeout_ms: float = 30_000) -> float:
    """Click the button labelled ``button`` (exactly), wait for ``needle``; ms from the press to it."""
    page.get_by_role("button", name=button, exact=True).click()
    shown = wait_shown(page, needle, timeout_ms)
    return shown - float(page.evaluate("window.__gelatoBench.press"))


def wait_busy(viewer: Any, timeout_s: float = 10.0) -> None:
    """Wait until the viewer has taken a job (it may finish at once: then a new turn is there)."""
    turns = len(viewer.session.turns)
    deadline = time.monotonic() + timeout_s
    while not viewer.busy and len(viewer.session.turns) == turns:
        if time.monotonic() > deadline:
            raise TimeoutError("the viewer took no job")
        time.sleep(0.005)


def big_sample(n_waypoints: int = 1000, n_objects: int = 20, seed: int = 0) -> dict[str, Any]:
    """A long path (2 m, a slow S) over a table with ``n_objects - 1`` primitives of every shape."""
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 1.0, n_waypoints)
    path = np.column_stack(
        [
            -1.0 + 2.0 * s,
            0.3 * np.sin(2.0 * np.pi * s),
            1.0 + 0.1 * np.cos(3.0 * np.pi * s),
            0.1 + 0.15 * np.sin(np.pi * s),
        ]
    )
    objects: list[dict[str, Any]] = [
        {"name": "table", "shape": "cuboid", "position": [0.0, 0.0, 0.7], "size": [2.4, 1.2, 0.04]}
    ]
    shapes = ("sphere", "cuboid", "cylinder", "cone", "capsule")
    for i in range(n_objects - 1):
        shape = shapes[i % len(shapes)]
        x = -0.9 + 1.8 * (i + 0.5) / (n_objects - 1)
        obj: dict[str, Any] = {
            "name": f"{shape} {i}",
            "shape": shape,
            "position": [x, rng.uniform(-0.5, 0.5), 0.78],
        }
        if shape == "sphere":
            obj["radius"] = 0.05
        elif shape == "cuboid":
            obj["size"] = [0.08, 0.08, 0.08]
        else:
            obj.update(radius=0.04, height=0.1)
        objects.append(obj)
    return {"objects": objects, "trajectory": path.tolist()}


def _stats(ms: list[float]) -> tuple[float, float]:
    return float(np.median(ms)), float(np.percentile(ms, 95))


def demo_case(context: Any, n_turns: int) -> dict[str, Any]:
    """Enter -> new path on the demo scene, and the two baselines."""
    from gelato.demo import demo_sample
    from gelato.session import Session
    from gelato.viz.viewer import Viewer

    words = list(DEMO_TURNS[:n_turns])
    warm = Session.from_sample(demo_sample())
    for w in ("move closer to the red bowl", "go higher", "slow down near the vase", "a bit more", "less"):
        warm.say(w)  # compiles and caches what the first turns would
    alone = Session.from_sample(demo_sample())
    for w in WARM_UP:  # the same history as the page's session below
        alone.say(w)
    solve_ms = []
    for w in words:
        reply = alone.say(w)
        assert reply.turn is not None and not reply.error, reply.message
        solve_ms.append(1e3 * reply.turn.elapsed_s)

    session = Session.from_sample(demo_sample())
    with Viewer(session, port=0) as viewer:
        page = open_viewer(context, viewer.url)
        for k, w in enumerate(WARM_UP):  # warm-up through the page
            enter(page, w, f"Shown: turn {k}")
        page_ms, turn_ms = [], []
        for k, w in enumerate(words, start=len(WARM_UP)):
            page_ms.append(enter(page, w, f"Shown: turn {k}"))
            turn_ms.append(1e3 * session.turns[k].elapsed_s)
        noop_ms = []
        last = len(session.turns) - 1
        for j in range(10):
            target = last - 1 - (j % 2)  # back and forth between two turns: nothing is solved
            noop_ms.append(click(page, history_button(session, target), f"Shown: turn {target}"))
        page.close()
    return {"solve": solve_ms, "page": page_ms, "turn": turn_ms, "noop": noop_ms}


def history_button(session: Any, index: int) -> str:
    from gelato.viz.viewer_panel import history_label

    return history_label(session.turns[index], session.current, session.lineage)


def big_case(context: Any, n_turns: int, export_dir: Path) -> dict[str, Any]:
    """A 1,000-waypoint path among 20 objects: turn time, and the page's liveness while it computes."""
    from gelato.session import Session
    from gelato.viz.viewer import Viewer

    words = ("move closer to the sphere 5", "go higher", "move closer to the cylinder 12", "a bit more")
    session = Session.from_sample(big_sample())
    with Viewer(session, port=0, export_path=export_dir / "OUT.json") as viewer:
        page = open_viewer(context, viewer.url, timeout_ms=120_000)
        page_ms, turn_ms, press_ms, gaps_ms = [], [], [], []
        export = page.get_by_role("button", name="Export", exact=True)
        for k, w in enumerate(words[:n_turns]):
            page.evaluate("window.__gelatoBench.ticks = []")
            box = instruction_box(page)
            box.fill(w)
            time.sleep(0.15)
            box.press("Enter")
            wait_busy(viewer)
            while viewer.busy:  # press Export while the turn computes: each press is refused at once
                previous = page.evaluate(_REFUSED_AT_JS, "Export")
                time.sleep(0.15)  # so that the refusal's time (tenths of a second) differs
                if not viewer.busy:
                    break
                export.click()
                try:
                    handle = page.wait_for_function(
                        _REFUSED_JS, arg=["Export", previous], polling="raf", timeout=5_000
                    )
                except Exception:  # the turn ended between the check and the press: Export ran
                    break
                press_ms.append(
                    float(handle.json_value()) - float(page.evaluate("window.__gelatoBench.press"))
                )
            wait_shown(page, f"Shown: turn {k}", timeout_ms=120_000)
            # when it first showed (the loop above may have been waiting on something else then)
            shown = float(page.evaluate(f"window.__gelatoBench.firstShown['{k}']"))
            page_ms.append(shown - float(page.evaluate("window.__gelatoBench.enter")))
            turn_ms.append(1e3 * session.turns[k].elapsed_s)
            ticks = page.evaluate("window.__gelatoBench.ticks")
            gaps_ms += [float(g) for g in np.diff(ticks)]
        page.close()
    return {"page": page_ms, "turn": turn_ms, "press": press_ms, "gaps": gaps_ms}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--turns", type=int, default=10, help="timed turns on the demo scene")
    parser.add_argument(
        "--big-turns", type=int, default=3, help="turns on the 1,000-waypoint scene (0: skip)"
    )
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix="gelato-bench-") as tmp, sync_playwright() as pw:
        context = launch(pw, Path(tmp) / "chromium-profile")
        try:
            demo = demo_case(context, args.turns)
            big = big_case(context, args.big_turns, Path(tmp)) if args.big_turns else None
        finally:
            context.close()

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{os.cpu_count()} cores, load average {load:.1f} at the end (other work slows the page's frames)")
    p50, p95 = _stats(demo["page"])
    s50, s95 = _stats(demo["solve"])
    t50, t95 = _stats(demo["turn"])
    n50, n95 = _stats(demo["noop"])
    print(f"demo scene: 40 waypoints, 8 objects, {len(demo['page'])} turns after warm-up, headless Chromium")
    print("| step | median ms | 95th percentile ms |")
    print("|---|---:|---:|")
    print(f"| Session.apply alone, same words (baseline) | {s50:.0f} | {s95:.0f} |")
    print(f"| the same turns' solve inside the viewer | {t50:.0f} | {t95:.0f} |")
    print(f"| page round trip without a solve: a click in the history (baseline) | {n50:.0f} | {n95:.0f} |")
    print(f"| **Enter -> the new path drawn** | **{p50:.0f}** | **{p95:.0f}** |")
    o50, o95 = _stats([p - t for p, t in zip(demo["page"], demo["turn"], strict=True)])
    print(f"| of which not the solve (Enter -> path minus the turn's solve) | {o50:.0f} | {o95:.0f} |")
    print(
        f"Enter -> path / Session.apply alone (median): {p50 / s50:.1f}x; / page round trip: {p50 / n50:.1f}x"
    )
    print(f"goal: Enter -> path <= 300 ms after warm-up (median) -> {'met' if p50 <= 300 else 'MISSED'}")
    if big is not None:
        b50 = float(np.median(big["page"]))
        bt50 = float(np.median(big["turn"]))
        print(f"\n1,000 waypoints, 20 objects: {len(big['page'])} turns")
        print("| measure | median ms | worst ms |")
        print("|---|---:|---:|")
        print(f"| the turn's solve | {bt50:.0f} | {max(big['turn']):.0f} |")
        print(f"| Enter -> the new path drawn | {b50:.0f} | {max(big['page']):.0f} |")
        rest = [p - t for p, t in zip(big["page"], big["turn"], strict=True)]
        print(f"| of which not the solve | {float(np.median(rest)):.0f} | {max(rest):.0f} |")
        if big["press"]:
            print(
                f"| a click while the turn computes -> its answer on the page ({len(big['press'])} clicks) | "
                f"{statistics.median(big['press']):.0f} | {max(big['press']):.0f} |"
            )
        if big["gaps"]:
            gaps = big["gaps"]
            print(
                f"| gap between 'working…' updates (sent every 250 ms) | {statistics.median(gaps):.0f} | "
                f"{max(gaps):.0f} |"
            )
        print(f"Enter -> path / solve (median): {b50 / bt50:.2f}x")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
