"""``gelato view``: the session of ``gelato session`` in a browser — a 3-D viewer on 127.0.0.1."""

from __future__ import annotations

import signal
import threading
from pathlib import Path
from types import FrameType
from typing import Any

import click

from gelato.cli._common import console, guard_outputs, llm_options, open_session

__all__ = ["view"]


def _interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt


@click.command()
@click.argument("sample", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--port",
    type=click.IntRange(0, 65535),
    default=None,
    help="TCP port on 127.0.0.1 [default 8090; 0 picks a free one; a busy port moves to the next free one].",
)
@click.option(
    "--save",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Rewrite this SESSION.json after every turn, undo, redo, reset and click in the history.",
)
@click.option(
    "--out",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Where Export writes the shown result (OUT.json) [default OUT.json next to --save, else here].",
)
@click.option("--agents", default=None, help="Comma-separated agents to run (default all).")
@click.option("--rounds", type=click.IntRange(1, 20), default=3, show_default=True)
@click.option(
    "--robot",
    "robot_name",
    help="Judge every turn on this arm too (panda), and draw it along the shown path with a time slider "
    "and Play; needs gelato[robot].",
)
@llm_options
def view(
    sample: Path,
    port: int | None,
    save: Path | None,
    out: Path | None,
    agents: str | None,
    rounds: int,
    robot_name: str | None,
    **llm: Any,
) -> int:
    """Correct SAMPLE's path in the browser: the scene in 3-D, an Instruction box, Undo/Redo/Reset/Export.

    \b
    Serves http://127.0.0.1:PORT (this machine only) until Ctrl-C. Type an instruction and press
    Enter; "more", "a bit more", "less", "too much", "undo", "redo", "reset" work as in `gelato
    session`. Click a turn in the history to show it. SAMPLE may also be a saved SESSION.json to go on
    with. With --robot the arm is drawn at the shown path's configurations (planned as `gelato robot`
    plans them), with a time slider, Play, and its contacts in red. Exit status 0 after Ctrl-C, 2 for
    bad input.
    """
    from gelato.viz.viewer import DEFAULT_PORT, Viewer

    guard_outputs([sample], [save, out])
    session = open_session(sample, agents, rounds, robot_name, llm)
    wanted = DEFAULT_PORT if port is None else port
    viewer = Viewer(session, port=wanted, save_path=save, export_path=out, robot=robot_name)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _interrupt)  # `kill` stops as cleanly as Ctrl-C
        # and Ctrl-C itself even where the viewer was started with SIGINT ignored (a non-interactive
        # shell's `&` does that; Python then never turns it into KeyboardInterrupt): found on CI
        signal.signal(signal.SIGINT, _interrupt)
    viewer.start()
    try:
        if wanted not in (0, int(viewer.url.rsplit(":", 1)[1])):
            console.print(f"port {wanted} is in use; took the next free one")
        console.print(f"gelato view: [bold]{viewer.url}[/] — open it in a browser; Ctrl-C stops")
        console.print(f"Export writes {viewer.export_path.resolve()}")
        if save is not None:
            console.print(f"every turn rewrites {save.resolve()}")
        threading.Event().wait()
    except KeyboardInterrupt:
        pass
    finally:
        viewer.stop()
    if save is not None:
        session.save(save)
        console.print(f"wrote {save}")
    console.print("gelato view: stopped")
    return 0
