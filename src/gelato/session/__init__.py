"""Multi-turn corrections over one scene: history, undo/redo, "more"/"less", saved sessions.

    from gelato.session import Session
    s = Session.from_sample("sample.json")
    s.apply("move closer to the red bowl")
    s.apply("a bit more")
    s.undo()
    s.save("SESSION.json")

See ``docs/session.md``.
"""

from gelato.errors import SessionError
from gelato.session.adjust import ADJUSTMENTS, COMMANDS
from gelato.session.session import HELP, Reply, Session
from gelato.session.turn import TURN_KINDS, Turn

__all__ = ["ADJUSTMENTS", "COMMANDS", "HELP", "TURN_KINDS", "Reply", "Session", "SessionError", "Turn"]
