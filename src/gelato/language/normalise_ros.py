"""A ROS engineer's shorthand, rewritten before the grammar reads it (rules of :mod:`.normalise`).

- **the robot's own frames and links**: "the end effector", "ee_link", "tool0", "the tcp link", "the
  flange" -> "the gripper" (what moves along the path; "the end effector" also read "end" as the goal);
- **abbreviations**: "traj" -> "trajectory", "vel" -> "velocity", "accel" -> "acceleration", "amp" before
  a length -> "amplitude" ("amp 2 cm"), "pos" -> "position";
- **a speed scaled by a number**: "scale vel 0.7", "scale the speed by 0.7", "multiply your speed by 1.25",
  "velocity scaling 0.5", "speed x 0.7" -> "0.7 times the speed" (a factor; the bare number was read as a
  speed of 0.7 m/s), "scale the speed to 70%" -> "70 % of the speed";
- **a signed speed change**: "-0.05 m/s", "-20%" opening a part (after ":" or a condition) -> "0.05 m/s
  slower", "20 % slower" (as "+0.05 m/s" is already faster): a change, never a negative speed; after "=",
  "to", "at" or "of" a negative speed stays the error it is;
- **a signed axis** ("+z", "-y", "along +x", "in the -z direction") is the direction word the scene's
  axes give it (:func:`signed_axes`, with the scene: in REP-103 axes "-y" is right, "+x" front); "+z
  segments" / "-z parts" are the rising / falling ones. An axis no direction word lies along is kept,
  and reported;
- **the scene's own frame**: "(base frame)", "in the base frame", "in world frame", "wrt base_link" go
  (directions are read in the scene's frame anyway); another frame ("in the tool frame") is kept, and
  reported (:data:`gelato.language.lexicon.UNSUPPORTED`).

No rule touches a word of a scene object.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

from gelato.language.amounts import find_amounts
from gelato.language.tokens import Token

__all__ = ["ROS_RULES", "signed_axes"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
#: the robot's own parts, by the names of its frames and links (after the chat rules: "ee" is "the gripper")
_ROBOT_NAMES = (("end", "effector", "link"), ("end", "effector's"),
                ("end", "effector"), ("endeffector",), ("gripper", "link"), ("tool0",), ("tool", "0"),
                ("tcp", "link"), ("tool", "link"), ("flange",), ("wrist", "link"))
_ROBOT_FIRST_WORDS = frozenset(p[0] for p in _ROBOT_NAMES)
_DETERMINERS = frozenset(["the", "your", "its", "my", "our", "this", "that"])
#: abbreviations and their words (``amp`` only before a number: "amp 2 cm")
_ABBREVIATIONS = {"traj": "trajectory", "trajs": "trajectories", "vel": "velocity", "vels": "velocities",
                  "accel": "acceleration", "decel": "deceleration", "pos": "position", "vel.": "velocity"}
_SCALING = frozenset(["scale", "scales", "scaled", "scaling", "multiply", "multiplied", "multiplying"])
_SPEEDS = frozenset(["speed", "velocity", "pace", "speeds", "velocities"])
_OWNERS = frozenset(["the", "your", "its", "my", "our", "all", "overall", "linear", "cartesian", "max",
                     "maximum", "nominal"])
_TIMES = frozenset(["x", "times", "by"])
#: words after which a negative speed is a speed asked for, never a change ("v = -0.05 m/s")
_ABSOLUTE_BEFORE = frozenset(["=", "to", "at", "of", "is", "be", "v", "speed", "velocity", "vel", "pace"])
#: the scene's own frame, by its ROS names: words that add nothing
_OWN_FRAMES = frozenset(["base", "world", "scene", "map", "odom", "base_link", "global", "robot"])
#: the direction words, in the order an axis is matched against them, and how each is said
_DIRECTIONS = {"right": "right", "left": "left", "front": "forward", "back": "backward", "up": "up",
               "down": "down"}
_UNIT = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
#: words before a signed axis that only say "in that direction" ("along +x", "in the -z direction")
_ALONG = (("in", "the"), ("along", "the"), ("towards", "the"), ("toward", "the"), ("along",), ("towards",),
          ("toward",), ("in",))
#: parts of the path a vertical signed axis qualifies ("+z segments": the rising ones)
_PARTS = frozenset(["segments", "segment", "parts", "part", "moves", "motion", "motions", "sections",
                    "portions", "stretches", "bits", "legs"])
# fmt: on


def _new(text: str, like: Token) -> Token:
    return Token(text, like.start, like.end, "word")


def _robot_names(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "the end effector", "ee_link", "tool0" -> "the gripper"."""
    words = [t.text for t in tokens]
    if _ROBOT_FIRST_WORDS.isdisjoint(words):
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        n = next((len(p) for p in _ROBOT_NAMES if tuple(words[k : k + len(p)]) == p), 0)
        if n and not taken & set(range(k, k + n)):
            if words[k] != "gripper" and not (out and out[-1].text in _DETERMINERS):
                out.append(_new("the", tokens[k]))
            out.append(Token("gripper", tokens[k].start, tokens[k + n - 1].end, "word"))
            k += n
            continue
        out.append(tokens[k])
        k += 1
    return out


def _abbreviations(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "traj" -> "trajectory", "vel" -> "velocity", "amp 2 cm" -> "amplitude 2 cm"."""
    words = [t.text for t in tokens]
    if _ABBREVIATIONS.keys().isdisjoint(words) and "amp" not in words:
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    for k, t in enumerate(tokens):
        nxt = tokens[k + 1] if k + 1 < len(tokens) else None
        if k in taken or t.kind != "word":
            out.append(t)
        elif t.text in _ABBREVIATIONS:
            out.append(replace(t, text=_ABBREVIATIONS[t.text]))
        elif t.text == "amp" and nxt is not None and (nxt.kind == "num" or nxt.text in ("=", "~", "of")):
            out.append(replace(t, text="amplitude"))
        else:
            out.append(t)
    return out


def _scaled_speed(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "scale vel 0.7", "multiply your speed by 1.25", "speed x 0.7" -> "0.7 times the speed"."""
    words = [t.text for t in tokens]
    if not (_SCALING | {"x"}) & set(words):
        return tokens
    taken = object_words(words)
    for k in range(len(words)):
        j = k
        if words[k] in _SCALING:  # "scale (the) speed (by) N"
            j += 1
            while j < len(words) and words[j] in _OWNERS:
                j += 1
            if j >= len(words) or words[j] not in _SPEEDS:
                continue
            noun = j
            j += 1
            if j < len(words) and words[j] in ("by", "to", "with"):
                j += 1
        elif words[k] in _SPEEDS and k + 1 < len(words) and words[k + 1] in ("x", "scaling", "scale"):
            noun, j = k, k + 2  # "speed x 0.7", "velocity scaling 0.5"
            if j < len(words) and words[j] in ("by", "to", "of"):
                j += 1
        else:
            continue
        if j >= len(tokens) or tokens[j].kind != "num" or taken & set(range(k, j + 1)):
            continue
        number = tokens[j]
        if j + 1 < len(tokens) and tokens[j + 1].text == "%":
            scaled = [number, tokens[j + 1], _new("of", number), _new("the", number), tokens[noun]]
            return [*tokens[:k], *scaled, *tokens[j + 2 :]]
        scaled = [number, _new("times", number), _new("the", number), tokens[noun]]
        return [*tokens[:k], *scaled, *tokens[j + 1 :]]
    return tokens


def _negative_changes(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "-z segments: -0.05 m/s" -> "... 0.05 m/s slower"; "-20%" -> "20 % slower"."""
    if not any(t.kind == "num" and t.text.startswith("-") for t in tokens):
        return tokens
    words = [t.text for t in tokens]
    amounts = {a.start: a for a in find_amounts(words) if a.kind in ("speed", "percent")}
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        amount = amounts.get(k)
        before = words[k - 1] if k else ""
        if amount is None or not t.text.startswith("-") or t.kind != "num" or before in _ABSOLUTE_BEFORE:
            out.append(t)
            k += 1
            continue
        slower = _new("slower", tokens[amount.end - 1])
        out += [replace(t, text=t.text[1:]), *tokens[k + 1 : amount.end], slower]
        k = amount.end
    return out


def _own_frame(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "(base frame)", "in the base frame", "in world frame", "wrt base" -> nothing."""
    words = [t.text for t in tokens]
    if "frame" not in words and "wrt" not in words and "base_link" not in words:
        return tokens
    taken = object_words(words)
    drop: set[int] = set()
    for k, w in enumerate(words):
        if w == "frame" and k > 0 and words[k - 1] in _OWN_FRAMES and not taken & {k - 1, k}:
            first = k - 1
            if first > 0 and words[first - 1] == "the":
                first -= 1
            if first > 0 and words[first - 1] in ("in", "wrt", "relative", "w.r.t"):
                first -= 1
            drop.update(range(first, k + 1))
        elif w == "wrt" and k + 1 < len(words) and words[k + 1] in _OWN_FRAMES:
            drop.update({k, k + 1})
    return [t for k, t in enumerate(tokens) if k not in drop]


def _axis_word(axis: str, axes: Any) -> str | None:
    """The direction word whose vector is the signed axis ("-y" -> "right" in REP-103 axes), or None."""
    sign = -1.0 if axis[0] == "-" else 1.0
    unit = _UNIT[axis[1]]
    for word in _DIRECTIONS:
        try:
            vector = axes.direction(word)
        except (AttributeError, ValueError):
            return None
        if sum(sign * u * float(v) for u, v in zip(unit, vector, strict=True)) > 0.999:
            return word
    return None


def signed_axes(tokens: Sequence[Token], axes: Any) -> list[Token]:
    """ "continue 50 mm along -y", "shift the traj +z 3 cm", "+z segments: faster" -> "... right", "... up
    3 cm", "rising segments: faster" (the scene's axes say which word each signed axis is)."""
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        signed = t.kind == "word" and len(t.text) == 2 and t.text[0] in "+-" and t.text[1] in _UNIT
        word = _axis_word(t.text, axes) if signed else None
        if word is None:
            out.append(t)
            k += 1
            continue
        said = [w.text for w in out[-2:]]
        n = next((len(p) for p in _ALONG if tuple(said[-len(p) :]) == p), 0)
        if n:
            del out[-n:]
        nxt = tokens[k + 1].text if k + 1 < len(tokens) else ""
        if nxt in _PARTS and word in ("up", "down"):
            out.append(replace(t, text="rising" if word == "up" else "falling"))
        elif nxt in _PARTS:  # "+x segments": no type limits a change to the parts along a horizontal axis
            out.append(t)
        else:
            out.append(replace(t, text=_DIRECTIONS[word]))
            k += nxt in ("direction", "axis")
        k += 1
    return out


_Rule = Callable[[list[Token], _ObjectWords], list[Token]]
#: the rules in the order they run, after the chat rules of :mod:`.normalise_chat`
ROS_RULES: tuple[_Rule, ...] = (_robot_names, _abbreviations, _own_frame, _scaled_speed, _negative_changes)
