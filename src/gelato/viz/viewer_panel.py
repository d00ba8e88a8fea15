"""The web viewer's panel as text: the shown turn, its checks with their numbers, the history, messages.

Pure functions from a session's state to Markdown and button labels, so that what the page says can be
tested without a browser. :mod:`gelato.viz.viewer` puts the strings into viser's GUI handles.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import to_hex

__all__ = [
    "check_line",
    "constraint_words",
    "escape_markdown",
    "history_label",
    "message_markdown",
    "shown_markdown",
    "speed_legend_html",
    "turn_verdict",
]

#: how the verdict of a check or a turn reads.
_PASSED, _FAILED = "✓", "✗"


def _num(value: Any) -> str:
    if value is None:
        return "–"
    if isinstance(value, float | np.floating):
        return f"{float(value):.3g}"
    return str(value)


def escape_markdown(text: str) -> str:
    """Text as Markdown that renders literally (no emphasis, no HTML, no table cells)."""
    for ch in "\\`*_{}[]<|#":
        text = text.replace(ch, "\\" + ch)
    return text


def constraint_words(constraint: Mapping[str, Any], names: Sequence[str] = ()) -> str:
    """A constraint in words: a carried hold as "keep turn 0: within 0.083 m of 'red bowl'", else the
    words it came from (its ``text``), else its description."""
    from gelato.constraints import parse_constraints
    from gelato.errors import GelatoError
    from gelato.session.adjust import CARRIED_KEY, hold_words

    if CARRIED_KEY in constraint:
        return hold_words(constraint)
    if constraint.get("text"):
        return f"“{constraint['text']}”"
    try:
        return parse_constraints([dict(constraint)], list(names) or None)[0].describe()
    except (GelatoError, IndexError):
        return " ".join(str(constraint.get(k)) for k in ("type", "direction", "target") if constraint.get(k))


def check_line(
    check: Mapping[str, Any], constraints: Sequence[Mapping[str, Any]] = (), names: Sequence[str] = ()
) -> str:
    """One observer check as a Markdown list item: verdict, what it measures, before → after, its rule.

    ``check`` is a check of OUT.json (``passed``, ``measure``, ``before``, ``after``, ``threshold``,
    ``rule``, optionally ``constraint`` and ``detail``); ``constraints`` are the turn's constraint dicts
    (the check's ``constraint`` indexes them), ``names`` the scene's object names.
    """
    mark = _PASSED if check.get("passed") else _FAILED
    index = check.get("constraint")
    name = ""
    if isinstance(index, int) and 0 <= index < len(constraints):
        name = f"#{index} {escape_markdown(constraint_words(constraints[index], names))}: "
    elif isinstance(index, int):
        name = f"#{index}: "
    elif check.get("kind"):
        name = f"{escape_markdown(str(check['kind']))}: "
    rule = str(check.get("rule") or "")
    threshold = check.get("threshold")
    if rule and threshold is not None:
        rule = rule.replace("threshold", _num(threshold))
    elif threshold is not None:
        rule = f"threshold {_num(threshold)}"
    for ascii_op, sign in ((">=", "≥"), ("<=", "≤"), (" - ", " − ")):
        rule = rule.replace(ascii_op, sign)
    line = (
        f"- {mark} {name}{escape_markdown(str(check.get('measure', '')))}: "
        f"**{_num(check.get('before'))} → {_num(check.get('after'))}**"
    )
    if rule:
        line += f" (needs {escape_markdown(rule)})"
    if check.get("detail"):
        line += f"; {escape_markdown(str(check['detail']))}"
    return line


def _safety_line(safety: Mapping[str, Any]) -> str:
    if not safety:
        return ""
    mark = _PASSED if safety.get("passed", True) else _FAILED
    line = f"- {mark} safety: min clearance **{_num(safety.get('min_clearance'))} m**"
    if safety.get("nearest_object"):
        line += f" to {escape_markdown(repr(safety['nearest_object']))}"
    if safety.get("margin") is not None:
        line += f" (needs ≥ {_num(safety['margin'])} m)"
    if safety.get("penetrating_waypoints"):
        line += f", {safety['penetrating_waypoints']} waypoints inside objects"
    return line


def turn_verdict(turn: Any) -> str:
    """``done`` (every check passed, nothing unsupported), ``done in part`` or ``not done``."""
    return "done" if turn.complete else ("done in part" if turn.success else "not done")


def shown_markdown(session: Any) -> str:
    """What the panel says about the shown path: which turn it is, its verdict, every check with numbers.

    Args:
        session: a :class:`gelato.session.Session` (``current``, ``turns``, ``current_turn``, ``scene``).
    """
    turn = session.current_turn
    count = len(session.turns)
    if turn is None:
        head = f"**Shown: the original path** ({count} turn{'s' if count != 1 else ''} in the history)"
        return head + "\n\nType an instruction and press Enter, e.g. “move closer to the red bowl”."
    names = session.scene.names
    mark = _PASSED if turn.complete else _FAILED
    lines = [
        f"**Shown: turn {turn.index}** of {count} · {mark} {turn_verdict(turn)} · "
        f"{1000.0 * float(turn.elapsed_s):.0f} ms",
        "",
        escape_markdown(turn.summary),
        "",
    ]
    lines += [check_line(c, turn.constraints, names) for c in turn.checks]
    safety = _safety_line(turn.safety)
    if safety:
        lines.append(safety)
    lines += [check_line(c) for c in getattr(turn, "sanity", ()) if not c.get("passed")]
    for item in turn.unsupported:
        lines.append(
            f"- {_FAILED} unsupported: “{escape_markdown(str(item.get('text', '')))}” — "
            f"{escape_markdown(str(item.get('reason', '')))}"
        )
    for conflict in getattr(turn, "conflicts", ()):
        lines.append(f"- {_FAILED} conflict: {escape_markdown(str(conflict.get('reason', '')))}")
    for kept in getattr(turn, "kept", ()):
        state = "still holds" if kept.get("passed") else "no longer holds"
        lines.append(
            f"- {_PASSED if kept.get('passed') else _FAILED} turn {kept.get('turn')} "
            f"“{escape_markdown(str(kept.get('instruction', '')))}” {state}"
        )
    if getattr(turn, "dropped", ()):
        dropped = ", ".join(str(i) for i in turn.dropped)
        lines.append(f"- the new words win over turn {dropped}: not kept")
    return "\n".join(lines)


def history_label(turn: Any, current: int, lineage: Sequence[int]) -> str:
    """The label of a turn's history button: ``▶`` the shown turn, ``·`` the turns it builds on, and
    the turn it was applied after when that is not the one just before (a branch of the tree)."""
    mark = "▶" if turn.index == current else ("·" if turn.index in lineage else " ")
    text = turn.instruction if len(turn.instruction) <= 44 else turn.instruction[:43] + "…"
    after = (
        f" (after {'the original' if turn.parent < 0 else turn.parent})"
        if turn.parent != turn.index - 1
        else ""
    )
    return f"{mark} {turn.index}: {text} {_PASSED if turn.complete else _FAILED}{after}"


def message_markdown(message: str, *, error: bool = False, working: bool = False) -> str:
    """The message line: the last reply, an error (unknown object, unsupported, ...) or ``working…``."""
    if working:
        return f"**working…** {escape_markdown(message)}"
    if error:
        return f"⚠ **{escape_markdown(message)}**"
    return escape_markdown(message)


def speed_legend_html(speed_min_mps: float, speed_max_mps: float, cmap: str = "turbo") -> str:
    """A colour bar of the current path's speed colours, labelled with the speeds at its ends (m/s)."""
    colors = colormaps[cmap](np.linspace(0.0, 1.0, 7))
    stops = ", ".join(to_hex(c) for c in colors)
    return (
        '<div style="font-size:0.8em;padding:0 0.75em 0.5em">'
        f"speed of the current path: {speed_min_mps:.3g} m/s"
        f'<div style="height:0.6em;margin:0.2em 0;border-radius:0.3em;'
        f'background:linear-gradient(to right, {stops})"></div>'
        f'<div style="text-align:right">{speed_max_mps:.3g} m/s</div>'
        "the original path is black; magenta dots are the targets' closest points</div>"
    )
