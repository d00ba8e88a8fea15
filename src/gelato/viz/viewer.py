"""The web viewer of a session (``gelato view``): a 3-D scene and a panel in the browser, on viser.

:class:`Viewer` serves a :class:`gelato.session.Session` on ``http://127.0.0.1:PORT``: the primitives as
meshes with their names, the original path in black, the shown path coloured by speed, the targets'
closest points, and a panel with the shown turn's checks and numbers, the history (click a turn to
show it), the **Instruction** input (Enter applies it through :meth:`Session.say`) and the buttons
**Undo**, **Redo**, **Reset** and **Export**. With ``robot`` (``gelato view --robot panda``) also the arm at
the shown path's configurations, a time slider, **Play**, and the arm's contacts highlighted
(:mod:`gelato.viz.viewer_arm`); it is planned again whenever the shown path changes.

Threads: viser runs its websocket loop in a thread of its own and calls the panel's callbacks from
a pool. The callbacks only hand work to one worker thread of the viewer, so a turn never runs on
viser's loop, and one turn runs at a time: what arrives while one computes is refused with a
message (the page says "working…" and keeps counting). What a job changes on the page goes out in
one batch (viser's ``atomic()``), path first, panel text last, so a page that shows the new panel
text has drawn the new path. What it takes to run on viser 1.1 is in :mod:`gelato.viz.viewer_viser`.
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from gelato._jsonio import write_json
from gelato.errors import GelatoError
from gelato.viz.viewer_panel import (
    history_label,
    message_markdown,
    shown_markdown,
    speed_legend_html,
    turn_verdict,
)
from gelato.viz.viewer_scene import (
    ViewerStyle,
    draw_markers,
    draw_objects,
    draw_path,
    scene_bounds,
    speed_colors,
    target_markers,
)
from gelato.viz.viewer_viser import (
    ENTER_FIX_HTML,
    disable_share_url,
    drop_idle_connections,
    import_viser,
    quiet_stdout,
)

__all__ = ["DEFAULT_PORT", "LOOPBACK", "Viewer"]

logger = logging.getLogger(__name__)

#: port of ``gelato view`` unless ``--port`` says otherwise (not viser's 8080, so that the viewer runs
#: next to another viser app or web service on the usual port).
DEFAULT_PORT = 8090
#: the only address the viewer listens on unless told otherwise: the page is never reachable from
#: another machine.
LOOPBACK = "127.0.0.1"

#: seconds between updates of the "working… 1.5 s" line while a turn computes.
_TICK_S = 0.25

_BUTTONS = (
    ("Undo", "ARROW_BACK_UP"),
    ("Redo", "ARROW_FORWARD_UP"),
    ("Reset", "RESTORE"),
    ("Export", "FILE_EXPORT"),
)


class Viewer:
    """A session in the browser: ``with Viewer(session) as v: print(v.url)``.

    Args:
        session: the :class:`gelato.session.Session` to show and drive (the viewer's worker thread is
            the only one that touches it while the viewer runs).
        host: address to listen on; the loopback address unless you mean to serve other machines.
        port: TCP port; ``0`` picks a free one. A port in use makes viser try the next ones (see
            :attr:`url` for the one it got).
        save_path: SESSION.json rewritten after every turn, undo, redo, reset and click in the history.
        export_path: where **Export** writes the shown result as OUT.json (default ``OUT.json`` next to
            ``save_path``, else in the working directory).
        style: how the scene is drawn.
        robot: a robot name (``"panda"``): draw that arm along the shown path, placed by the session's
            sample's ``robot`` entry (else at the scene origin) and planned as ``gelato robot`` plans it.

    Raises:
        InputError: an unknown robot, a robot entry of another model, yourdfpy missing (with ``robot``).
    """

    def __init__(
        self,
        session: Any,
        *,
        host: str = LOOPBACK,
        port: int = DEFAULT_PORT,
        save_path: str | Path | None = None,
        export_path: str | Path | None = None,
        style: ViewerStyle | None = None,
        robot: str | None = None,
    ) -> None:
        self.session = session
        self.host = host
        self.port = port
        self.save_path = Path(save_path) if save_path is not None else None
        if export_path is None:
            export_path = (self.save_path.parent if self.save_path else Path.cwd()) / "OUT.json"
        self.export_path = Path(export_path)
        self.style = style or ViewerStyle()
        self._server: Any = None
        self._lock = threading.Lock()
        self._jobs: queue.Queue[tuple[str, Callable[[], None]] | None] = queue.Queue()
        self._idle = threading.Event()
        self._idle.set()
        self._stopping = threading.Event()
        self._working: tuple[str, float] | None = None  # (what, started at) while a job runs
        self._message = ("", False)  # (text, is an error)
        self._refused = ""  # what was refused while the running job computes
        self._threads: list[threading.Thread] = []
        self._history_buttons: list[Any] = []
        self.revision = 0  #: how many times the page was redrawn (tests and benchmarks wait on it)
        self.arm: Any = None  #: the arm's view (:class:`gelato.viz.viewer_arm.ArmView`) with ``robot``
        if robot is not None:
            from gelato.viz.viewer_arm import ArmView
            from gelato.viz.viewer_robot import ArmPlanner

            self.arm = ArmView(ArmPlanner.from_session(robot, session), self.style)

    # -- lifecycle ---------------------------------------------------------------------------------
    @property
    def url(self) -> str:
        """``http://HOST:PORT`` of the running viewer (the port viser actually bound)."""
        if self._server is None:
            raise RuntimeError("the viewer is not running; call start() first")
        return f"http://{self.host}:{self._server.get_port()}"

    @property
    def busy(self) -> bool:
        """True while a turn (or undo, export, ...) is being computed."""
        return not self._idle.is_set()

    def start(self) -> Viewer:
        """Start the server, draw the scene and the panel; returns at once (the server runs in threads)."""
        if self._server is not None:
            return self
        viser = import_viser()
        if self.host not in (LOOPBACK, "localhost", "::1"):
            logger.warning(
                "the viewer listens on %s: other machines can reach it and drive the session", self.host
            )
        with quiet_stdout():
            self._server = viser.ViserServer(host=self.host, port=self.port, label="gelato", verbose=False)
        disable_share_url(self._server)
        self._build_panel()
        self._draw_static()
        if self.arm is not None:
            self.arm.start()
        self._stopping.clear()
        self._threads = [
            threading.Thread(target=self._work, name="gelato-viewer-turns", daemon=True),
            threading.Thread(target=self._tick, name="gelato-viewer-ticker", daemon=True),
        ]
        for t in self._threads:
            t.start()
        self._refresh()
        logger.info("viewer on %s", self.url)
        return self

    def stop(self, timeout_s: float = 10.0) -> None:
        """Finish the running job (at most ``timeout_s``), stop the worker and the server."""
        if self._server is None:
            return
        self._stopping.set()
        self._jobs.put(None)
        for t in self._threads:
            t.join(timeout=timeout_s)
        if self.arm is not None:
            self.arm.stop(timeout_s)
        drop_idle_connections(self._server)
        with quiet_stdout():
            self._server.stop()
        self._server = None
        self._threads = []

    def __enter__(self) -> Viewer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def wait_idle(self, timeout_s: float | None = None) -> bool:
        """Block until no job is running (the page has been sent its update); False on timeout."""
        return self._idle.wait(timeout_s)

    # -- what the page's controls do (also callable from Python) ------------------------------------
    def submit(self, text: str) -> bool:
        """Apply ``text`` as if typed into **Instruction** + Enter; False (and a message) while busy."""
        text = " ".join(text.split())
        if not text:
            return False
        return self._enqueue(f"“{text}”", lambda: self._say(text))

    def press(self, button: str) -> bool:
        """Press **Undo**, **Redo**, **Reset** or **Export**; False (and a message) while busy."""
        name = button.strip().lower()
        if name == "export":
            return self._enqueue("Export", self._export)
        if name in ("undo", "redo", "reset"):
            return self._enqueue(button.capitalize(), lambda: self._say(name))
        raise ValueError(f"unknown button {button!r}; buttons: Undo, Redo, Reset, Export")

    def show(self, index: int) -> bool:
        """Show turn ``index`` (-1: the original), as a click in the history does."""
        label = "the original path" if index < 0 else f"turn {index}"
        return self._enqueue(f"showing {label}", lambda: self._show(index))

    # -- the worker ---------------------------------------------------------------------------------
    def _enqueue(self, what: str, job: Callable[[], None]) -> bool:
        with self._lock:
            if self._server is None or self._stopping.is_set():
                return False
            if self._working is not None:
                elapsed = time.perf_counter() - self._working[1]
                self._refused = (
                    f"{what} was not done (at {elapsed:.1f} s): one thing at a time, try again when this "
                    "one is done."
                )
                self._show_message_locked()
                return False
            self._working = (what, time.perf_counter())
            self._refused = ""
            self._idle.clear()
            self._show_message_locked()
        self._jobs.put((what, job))
        return True

    def _work(self) -> None:
        while True:
            item = self._jobs.get()
            if item is None:
                return
            what, job = item
            t0 = time.perf_counter()
            try:
                job()
            except Exception as exc:  # a bug of ours: said on the page, which goes on
                logger.exception("viewer job %s failed", what)
                self._message = (f"internal error while doing {what}: {type(exc).__name__}: {exc}", True)
            t1 = time.perf_counter()
            try:
                self._refresh()
            except Exception:
                logger.exception("viewer redraw failed")
            finally:
                logger.debug(
                    "%s: %.0f ms, redraw %.0f ms", what, 1e3 * (t1 - t0), 1e3 * (time.perf_counter() - t1)
                )
                with self._lock:
                    self._working = None
                    self._refused = ""
                    self._show_message_locked()
                    self._idle.set()

    def _tick(self) -> None:
        while not self._stopping.wait(_TICK_S):
            with self._lock:
                if self._working is not None and time.perf_counter() - self._working[1] >= _TICK_S:
                    self._show_message_locked()

    def _say(self, text: str) -> None:
        reply = self.session.say(text)
        message = reply.message
        if reply.kind == "quit":
            message = "the viewer keeps running: press Ctrl-C in its terminal to stop it."
        elif reply.kind in ("undo", "redo", "reset"):
            message = f"{reply.kind}: {message}"
        elif reply.kind == "turn" and reply.turn is not None:
            t = reply.turn
            message = f"applied “{t.instruction}” in {1000.0 * t.elapsed_s:.0f} ms: {turn_verdict(t)}"
        self._message = (message, bool(reply.error))
        if not reply.error and reply.kind in ("turn", "undo", "redo", "reset"):
            self._save()

    def _show(self, index: int) -> None:
        try:
            self.session.show(index)
        except GelatoError as exc:
            self._message = (str(exc), True)
            return
        self._message = ("showing the original path" if index < 0 else f"showing turn {index}", False)
        self._save()

    def _export(self) -> None:
        try:
            write_json(self.export_path, self.session.to_out_dict())
        except (OSError, GelatoError) as exc:
            self._message = (f"could not write {self.export_path}: {exc}", True)
            return
        shown = "the original path" if self.session.current < 0 else f"turn {self.session.current}"
        self._message = (f"exported {shown} to {self.export_path.resolve()}", False)

    def _save(self) -> None:
        if self.save_path is None:
            return
        try:
            self.session.save(self.save_path)
        except (OSError, GelatoError) as exc:
            self._message = (f"{self._message[0]} — but {self.save_path} could not be written: {exc}", True)

    # -- the page -----------------------------------------------------------------------------------
    def _build_panel(self) -> None:
        viser = import_viser()
        gui = self._server.gui
        gui.configure_theme(control_width="large", show_logo=False, show_share_button=False)
        with gui.add_form(None) as form:
            self._instruction = gui.add_text(
                "Instruction",
                "",
                hint="Enter applies it to the shown path; also: more, a bit more, less, undo, redo, reset.",
            )
        form.on_submit(lambda _event: self._on_submit())
        self._buttons = {}
        for name, icon in _BUTTONS:
            button = gui.add_button(name, icon=getattr(viser.Icon, icon))
            button.on_click(lambda _event, name=name: self.press(name))
            self._buttons[name] = button
        self._message_md = gui.add_markdown("")
        if self.arm is not None:
            self.arm.build_panel(self._server)
        self._shown_md = gui.add_markdown("")
        self._history = gui.add_folder("History")
        with self._history:
            self._original_button = gui.add_button("original path", color="gray")
            self._original_button.on_click(lambda _event: self.show(-1))
        self._legend = gui.add_html("")
        files = [f"**Export** writes `{self.export_path.resolve()}`"]
        if self.save_path is not None:
            files.append(f"every turn rewrites `{self.save_path.resolve()}`")
        gui.add_markdown(" · ".join(files))
        gui.add_html(ENTER_FIX_HTML)

    def _on_submit(self) -> None:
        text = str(self._instruction.value)
        if self.submit(text):
            self._instruction.value = ""

    def _draw_static(self) -> None:
        session, scene_api = self.session, self._server.scene
        original = np.asarray(session.original, dtype=np.float64)
        shown_too = [] if self.arm is None else [self.arm.extent_points()]  # the camera frames the arm too
        self._bounds = scene_bounds(session.scene, [original, *shown_too])
        up = session.scene.axes.up
        # plain lights, no shadows, no environment map: they cost more than they show here, and a
        # browser without a GPU (software WebGL) pays for every frame — twice as long with them
        scene_api.configure_default_lights(enabled=True, cast_shadow=False)
        scene_api.configure_environment_map(hdri=None)
        scene_api.add_light_ambient("/lights/ambient", intensity=1.4)  # what the map's light gave
        scene_api.set_up_direction(tuple(float(u) for u in up))
        centre = 0.5 * (self._bounds[0] + self._bounds[1])
        extent = float(np.max(self._bounds[1] - self._bounds[0]))
        # from the front left, above; the point looked at is shifted to the screen's right so that the
        # scene sits left of the panel, which covers the right third of the page
        eye = centre + extent * (np.array([-0.45, -0.8, 0.0]) + 0.6 * up)
        right = np.cross(centre - eye, up)
        right /= max(float(np.linalg.norm(right)), 1e-9)
        camera = self._server.initial_camera
        camera.look_at = tuple(centre + 0.22 * extent * right)
        camera.position = tuple(eye + 0.22 * extent * right)
        meshes = draw_objects(scene_api, session.scene, self._bounds, self.style)
        if self.arm is not None:
            self.arm.draw(meshes)
        draw_path(scene_api, "/paths/original", original, self.style.original_color, self.style)

    def _refresh(self) -> None:
        """Redraw the shown path and its markers, then the panel with the job's message: one batch, path
        first, so that a page showing the new panel text has drawn the new path."""
        session = self.session
        shown = np.asarray(session.trajectory, dtype=np.float64)
        original = np.asarray(session.original, dtype=np.float64)
        turn = session.current_turn
        if self.arm is not None:  # planned first (slow), so that the batch below stays short
            self.arm.show_path(shown)
        lo = float(min(original[:, 3].min(), shown[:, 3].min()))
        hi = float(max(original[:, 3].max(), shown[:, 3].max()))
        scene_api = self._server.scene
        with self._server.atomic():
            if turn is None:
                scene_api.remove_by_name("/paths/current")
                draw_markers(scene_api, [], self.style)
            else:
                colors = speed_colors(shown[:, 3], lo, hi, self.style.speed_cmap)
                thicker = replace(self.style, path_thickness_m=1.5 * self.style.path_thickness_m)
                draw_path(scene_api, "/paths/current", shown, colors, thicker)
                targets = [c["target"] for c in turn.constraints if isinstance(c.get("target"), str)]
                draw_markers(scene_api, target_markers(shown, session.scene, targets), self.style)
            self._shown_md.content = shown_markdown(session)
            self._message_md.content = message_markdown(self._message[0], error=self._message[1])
            self._legend.content = speed_legend_html(lo, hi, self.style.speed_cmap)
            self._update_history()
            self._buttons["Undo"].disabled = not session.can_undo
            self._buttons["Redo"].disabled = not session.can_redo
            self.revision += 1

    def _update_history(self) -> None:
        """One button per turn (added as turns come; turns are never removed), the shown one coloured."""
        session = self.session
        lineage = list(session.lineage)
        current = session.current
        self._set_button(self._original_button, ("▶ " if current < 0 else "") + "original path", current < 0)
        turns = session.turns
        for turn in turns[len(self._history_buttons) :]:
            with self._history:
                button = self._server.gui.add_button(history_label(turn, current, lineage), color="gray")
            button.on_click(lambda _event, i=turn.index: self.show(i))
            self._history_buttons.append(button)
        for turn, button in zip(turns, self._history_buttons, strict=False):
            self._set_button(button, history_label(turn, current, lineage), turn.index == current)

    @staticmethod
    def _set_button(button: Any, label: str, shown: bool) -> None:
        color = None if shown else "gray"
        if button.label != label:
            button.label = label
        if button.color != color:
            button.color = color

    def _show_message_locked(self) -> None:
        """Put the message (or "working…") on the page; the caller holds ``self._lock``."""
        if self._server is None:
            return
        if self._working is not None:
            what, started = self._working
            text = message_markdown(f"{what} ({time.perf_counter() - started:.1f} s)", working=True)
            if self._refused:
                text += "\n\n" + message_markdown(self._refused, error=True)
        else:
            text = message_markdown(self._message[0], error=self._message[1])
        if self._message_md.content != text:
            self._message_md.content = text
