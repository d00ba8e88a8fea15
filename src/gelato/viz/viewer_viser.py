"""What the web viewer needs around viser 1.1: its import, its prints, and three of its quirks.

Each piece says what it works around and what happens without it, so that it can go when viser
changes:

- :data:`ENTER_FIX_HTML`: Enter right after typing would apply a stale instruction;
- :func:`drop_idle_connections`: stopping the server with a browser tab open took seconds;
- :func:`disable_share_url`: viser's share button opens a public tunnel to the page.
"""

from __future__ import annotations

import asyncio
import contextlib
import html
import io
import logging
from collections.abc import Iterator
from typing import Any

from gelato.errors import InputError

__all__ = ["ENTER_FIX_HTML", "disable_share_url", "drop_idle_connections", "import_viser", "quiet_stdout"]

logger = logging.getLogger(__name__)

# viser 1.1's client sends GUI messages through one throttled sender (at most one per 50 ms) that
# keeps only the newest pending message: pressing Enter less than 50 ms after the last keystroke
# makes the form's submit replace the pending text update, and the server would apply a stale text
# (tests/viz/test_viewer_browser.py shows it). This script (run once, from an <img onerror> in the
# panel's HTML, the only way viser's client runs page code) holds such an Enter until the pending
# text has gone out, then submits the form. A later Enter goes through at once.
_ENTER_AFTER_MS = 70
_ENTER_FIX_JS = f"""
(function () {{
  if (window.__gelatoEnterFix) return;
  window.__gelatoEnterFix = true;
  var lastInput = -1e9;
  document.addEventListener('input', function (e) {{
    if (e.target && e.target.form) lastInput = performance.now();
  }}, true);
  document.addEventListener('keydown', function (e) {{
    var t = e.target;
    if (e.key !== 'Enter' || e.isComposing || !t || t.tagName !== 'INPUT' || !t.form) return;
    var wait = {_ENTER_AFTER_MS} - (performance.now() - lastInput);
    if (wait <= 0) return;
    e.preventDefault();
    e.stopPropagation();
    var form = t.form;
    setTimeout(function () {{ form.requestSubmit(); }}, wait);
  }}, true);
}})();
"""
#: the panel HTML that installs the Enter fix (an invisible image whose loading fails on purpose)
ENTER_FIX_HTML = f'<img src="data:," alt="" style="display:none" onerror="{html.escape(_ENTER_FIX_JS)}">'


def import_viser() -> Any:
    """The ``viser`` module, or an :class:`InputError` that says how to install it."""
    try:
        import viser
    except ImportError:
        raise InputError("the web viewer needs viser; install it with: pip install 'gelato[view]'") from None
    return viser


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Swallow what viser prints (a banner on start, a line on stop): the CLI prints the URL itself."""
    with contextlib.redirect_stdout(io.StringIO()):
        yield


def disable_share_url(server: Any) -> None:
    """No public share tunnel: drop the handler of the share button's request (the panel hides it)."""
    from viser import _messages

    with contextlib.suppress(AssertionError, AttributeError, KeyError):
        server._websock_server.unregister_handler(_messages.ShareUrlRequest)


def drop_idle_connections(server: Any) -> None:
    """Abort the sockets a browser opened ahead of time and never sent a request on.

    Browsers keep such spare connections; on shutdown, websockets (under viser) waits for each to time
    out (10 s, its ``open_timeout``), so stopping the server, and Ctrl-C of ``gelato view`` with a tab
    open, hung for 5 s and left viser's thread running. Cancelling a handshake aborts its socket
    (websockets' own handler does it).
    """

    async def drop() -> int:
        dropped = 0
        for task in asyncio.all_tasks():
            coro = task.get_coro()
            frame = getattr(coro, "cr_frame", None)
            if getattr(coro, "__qualname__", "") != "Server.conn_handler" or frame is None:
                continue
            connection = frame.f_locals.get("connection")
            state = getattr(getattr(connection, "protocol", None), "state", None)
            if getattr(state, "name", "") == "CONNECTING":
                task.cancel()
                dropped += 1
        return dropped

    try:
        future = asyncio.run_coroutine_threadsafe(drop(), server.get_event_loop())
        logger.debug("dropped %d idle connections", future.result(timeout=2.0))
    except Exception:  # the loop is gone, or websockets changed: stopping only takes longer
        logger.debug("could not drop idle connections", exc_info=True)
