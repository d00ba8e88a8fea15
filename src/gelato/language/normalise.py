"""Constructions rewritten to the words the grammar reads, before an instruction is split into clauses.

The word tables list phrases in their usual order; English also says them in forms that no list of
phrases can keep up with. Each rule here turns one *construction* (not one phrase) into the canonical
words, keeping every token's offsets into the original text (a constraint's ``text`` is still what the
user wrote):

- **a particle verb split by its object**: "speed *it* up", "bump *the speed* up", "carry *it* on",
  "smooth *the corners* out" -> "speed up it", "bump up the speed", ... when the verb with its particle
  is a phrase of the tables (:func:`_particle_verbs`);
- **"over-" + a verb of moving**: "overfly", "overflying the X" -> "fly over", "flying over the X";
- **a count of more units**: "three *more* inches", "5 *extra* cm" -> "three inches", "5 cm";
- **"at or below" / "at or above"**: the comparison itself ("stay at or below 1.2 m" -> "below 1.2 m");
- **a space named by its owner**: "the monitor's airspace" -> "the airspace above the monitor", "the
  vase's vicinity" -> "the vicinity of the vase";
- **"on" + an -ing form**: a time, "after" for a verb of arriving or passing ("on reaching the goal" ->
  "after reaching the goal"), "when" for another ("on approaching the toaster" -> "when approaching ...");
- **"the moment / the instant / the minute (that)" + a subject**, and **"as" + a subject**: "when" ("the
  moment the gripper gets close to the basket, ...", "finish early as you approach the shelf");
- **"up to the X"** opening a clause: "until the X" ("up to the toaster, keep it slow");
- **a precise place**: "finish *right* at the X", "end *exactly* beside the X" -> "finish at the X", ...
  ("right" after a verb of ending or being, before a place, is no direction);
- and the constructions of :mod:`.normalise_edits`: refraining and ceasing as negation ("keep from going
  over the X"), "back" as "again" after a verb of speed ("ramp back down"), "hold" before a speed, a
  range with its axis said at each end ("between z = 0.8 and z = 1.2");
- run first: chat wording (:mod:`.normalise_chat`), ROS shorthand (:mod:`.normalise_ros`: "traj", "vel",
  "scale vel 0.7", "-0.05 m/s"), requirements-document English (:mod:`.normalise_spec`: "shall", "its
  speed shall be reduced by 40%") and a novice's polite wording (:mod:`.normalise_polite`: "I'm sorry if
  ..., but", "if it isn't too much trouble"), then the seventh set's voices (:mod:`.normalise_voice`);
  an email's labels, a question's frame and British wording (:mod:`.normalise_mail`) and terse keyword
  notes (:mod:`.normalise_terse`) run right after the chat wording.

No rule touches a word of a scene object ("the overpass", "the building blocks").
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from functools import lru_cache
from typing import Any

from gelato.language.amounts import LENGTH_UNITS_M, NUMBER_WORDS
from gelato.language.function_words import REGION_NOUNS
from gelato.language.lexicon import Entry, phrase_table
from gelato.language.morphology import inflections
from gelato.language.normalise_chat import CHAT_RULES
from gelato.language.normalise_edits import EDIT_RULES
from gelato.language.normalise_goals import GOAL_RULES
from gelato.language.normalise_mail import MAIL_RULES
from gelato.language.normalise_math import MATH_RULES
from gelato.language.normalise_polite import POLITE_RULES
from gelato.language.normalise_reasons import REASON_RULES
from gelato.language.normalise_ros import ROS_RULES
from gelato.language.normalise_spec import SPEC_RULES
from gelato.language.normalise_terse import TERSE_RULES
from gelato.language.normalise_voice import VOICE_RULES
from gelato.language.spelling import correct_spelling
from gelato.language.tokens import Token

__all__ = ["normalise"]

# fmt: off
#: particles of particle verbs ("speed up", "slow down", "carry on", "smooth out", "round off")
_PARTICLES = frozenset(["up", "down", "on", "off", "out", "away", "back"])
#: what may stand between a verb and its particle: a pronoun, or a determiner and one of these nouns
_SPLITTING_PRONOUNS = frozenset(["it", "them", "this", "that", "things", "everything"])
_SPLITTING_NOUNS = frozenset(["speed", "pace", "velocity", "path", "trajectory", "motion", "movement",
                              "route", "corners", "corner", "turns", "bends", "kinks", "edges"])
_SPLITTING_DETERMINERS = frozenset(["the", "your", "its", "our", "my", "all", "all the", "every", "each",
                                    "those", "these"])
#: verbs of moving that "over-" makes "go over" ("overfly": fly over)
_OVER_VERBS = ("fly",)
#: words of "more of the unit" between a number and its unit ("three *more* inches")
_MORE = frozenset(["more", "extra", "further", "farther", "additional"])
#: comparisons "at or ..." stands before ("at or below 1.2 m": below 1.2 m)
_AT_OR = frozenset(["below", "under", "beneath", "underneath", "above", "over", "lower", "higher"])
#: spaces above an object: a possessive before them is the space *above* its owner
_SPACES_ABOVE = frozenset(["airspace", "air space", "overhead"])
#: nouns of a moment ("the moment the gripper ..."): a subordinator like "when"
_MOMENTS = frozenset(["moment", "instant", "minute", "second"])
#: words that may open the clause a moment noun introduces (its subject)
_SUBJECTS = frozenset(["the", "you", "it", "we", "your", "its", "robot", "i"])
#: words after which a new clause opens ("..., and the moment it comes within ...")
_COORDINATORS = frozenset(["and", "but", "then", "so", "or"])
#: subjects after which "as" is "when" ("as *you* approach the shelf", "as the *gripper* nears the vase")
_AS_PRONOUNS = frozenset(["you", "it", "we"])
_MOVING_NOUNS = frozenset(["gripper", "robot", "arm", "tool", "hand", "path", "trajectory", "motion", "end",
                           "effector", "tcp", "tip", "manipulator"])  # fmt: skip
#: what may follow "up to" for it to be "until" ("up to *the* toaster")
_DETERMINERS_AFTER_UP_TO = frozenset(["the", "your", "that", "this"])
#: adverbs of precision before a place ("right at", "exactly beside")
_PRECISELY = frozenset(["right", "exactly", "just", "precisely", "directly"])
#: verbs of ending or being somewhere, after which such an adverb is no direction
_ENDING_OR_BEING = frozenset(["finish", "finishes", "end", "ends", "stop", "stops", "terminate", "terminates",
                              "start", "starts", "begin", "begins", "be", "is", "stay", "stays", "remain",
                              "remains", "sit", "sits", "lie", "lies", "land", "lands", "arrive", "arrives",
                              "rest", "up"])  # fmt: skip
#: prepositions of a place
_PLACE_WORDS = frozenset(["at", "beside", "by", "on", "in", "next", "near", "alongside", "against", "onto",
                          "inside", "behind"])  # fmt: skip
#: -ing forms after which "on" is "after" ("on reaching the goal"); "on approaching" is "when"
_ARRIVING_OR_PASSING = frozenset(["reaching", "arriving", "passing", "clearing", "leaving", "finishing",
                                  "completing", "getting", "hitting", "crossing", "exiting"])  # fmt: skip
#: -ing words that stay nouns after "on" ("on the ceiling" has no -ing after "on" anyway)
_ON_NOUNS = frozenset(["ceiling", "building", "railing", "landing", "setting", "opening", "wing", "ring",
                       "string", "thing", "everything", "something", "nothing", "anything", "top"])
# fmt: on


#: indices of the words (of the list given) that belong to scene object names
_ObjectWords = Callable[[Sequence[str]], set[int]]


@lru_cache(maxsize=1)
def _table() -> dict[tuple[str, ...], Entry]:
    return phrase_table()


def _synthetic(text: str, like: Token) -> Token:
    """A word the rewrite adds, at the place of the token it comes from."""
    return Token(text, like.start, like.end, "word")


def _is_number(token: Token) -> bool:
    return token.kind == "num" or token.text in NUMBER_WORDS


# -- the rules ---------------------------------------------------------------------------------------


def _object_between(tokens: Sequence[Token], i: int) -> int:
    """How many tokens from ``tokens[i]`` are the object a particle verb may stand around ("it", "the
    speed", "all the corners"), or 0."""
    if i < len(tokens) and tokens[i].text in _SPLITTING_PRONOUNS:
        return 1
    for det_words in (2, 1):
        det = " ".join(t.text for t in tokens[i : i + det_words])
        noun = tokens[i + det_words].text if i + det_words < len(tokens) else ""
        if det in _SPLITTING_DETERMINERS and noun in _SPLITTING_NOUNS:
            return det_words + 1
    return 0


def _particle_verb(words: Sequence[str]) -> bool:
    """Is ``words`` (a verb, its particle, maybe its object) a phrase of the tables, not an unsupported
    one ("pick up" stays a manipulation)?"""
    table = _table()
    for length in range(len(words), 1, -1):
        entry = table.get(tuple(words[:length]))
        if entry is not None:
            return entry.category != "unsupported"
    return False


def _particle_verbs(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "speed it up", "bump the speed up", "carry it on" -> "speed up it", "bump up the speed", ..."""
    taken = object_words([t.text for t in tokens])
    out = list(tokens)
    i = 0
    while i < len(out):
        n = _object_between(out, i + 1)
        j = i + 1 + n
        if n and j < len(out) and out[j].text in _PARTICLES and not taken & set(range(i, j + 1)):
            split = [t.text for t in out[i : j + 1]]
            joined = [out[i].text, out[j].text, *(t.text for t in out[i + 1 : j])]
            if not _particle_verb(split) and _particle_verb(joined):
                out[i + 1 : j + 1] = [out[j], *out[i + 1 : j]]
                i = j
        i += 1
    return out


@lru_cache(maxsize=1)
def _over_compounds() -> dict[str, str]:
    """ "overfly" -> "fly", "overflying" -> "flying", ... (the verb a compound with "over-" is made of)."""
    out = {}
    for verb in _OVER_VERBS:
        for form in {verb, *inflections(verb)}:
            out["over" + form] = form
    return out


def _over_verbs(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "overflying the X" -> "flying over the X"."""
    compounds = _over_compounds()
    taken = object_words([t.text for t in tokens])
    out: list[Token] = []
    for k, t in enumerate(tokens):
        verb = compounds.get(t.text)
        if verb is None or k in taken:
            out.append(t)
            continue
        out += [replace(t, text=verb), _synthetic("over", t)]
    return out


def _more_units(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "three more inches", "5 extra cm" -> "three inches", "5 cm"."""
    out: list[Token] = []
    for k, t in enumerate(tokens):
        if (
            t.text in _MORE
            and 0 < k < len(tokens) - 1
            and _is_number(tokens[k - 1])
            and tokens[k + 1].text in LENGTH_UNITS_M
        ):
            continue
        out.append(t)
    return out


def _at_or(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "at or below 1.2 m" -> "below 1.2 m"."""
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        if (
            tokens[k].text == "at"
            and k + 2 < len(tokens)
            and tokens[k + 1].text == "or"
            and tokens[k + 2].text in _AT_OR
        ):
            k += 2
            continue
        out.append(tokens[k])
        k += 1
    return out


def _owner_spaces(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "the monitor's airspace" -> "the airspace above the monitor"; "the vase's vicinity" -> "the
    vicinity of the vase" (only for an owner that is a scene object's name or word)."""
    owners = object_words([t.text.removesuffix("'s") for t in tokens])
    out: list[tuple[int, Token]] = []  # (index in ``tokens``, token)
    k = 0
    while k < len(tokens):
        t = tokens[k]
        space = tokens[k + 1].text if k + 1 < len(tokens) else ""
        if not (t.text.endswith("'s") and k in owners and (space in REGION_NOUNS or space in _SPACES_ABOVE)):
            out.append((k, t))
            k += 1
            continue
        first = k  # the owner's first word ("the *cutting* board's airspace")
        kept_indices = {i for i, _ in out}
        while first - 1 in owners and first - 1 in kept_indices:
            first -= 1
        kept = [(i, x) for i, x in out if i < first]
        owner = [x for i, x in out if i >= first] + [replace(t, text=t.text.removesuffix("'s"))]
        det = kept[-1][1] if kept and kept[-1][1].text in ("the", "your", "its") else _synthetic("the", t)
        if kept and kept[-1][1] is det:
            kept.pop()
        relation = "above" if space in _SPACES_ABOVE else "of"
        rewritten = [det, tokens[k + 1], _synthetic(relation, tokens[k + 1]), _synthetic("the", t), *owner]
        out = kept + [(k, x) for x in rewritten]
        k += 2
    return [x for _, x in out]


def _on_doing(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "on reaching the goal", "on passing the mug" -> "after reaching ...", "after passing ..."; "on
    approaching the toaster" -> "when approaching ...": "on" before the -ing form of a verb is a time — once
    done for a verb of arriving or passing, while doing for any other."""
    taken = object_words([t.text for t in tokens])
    out = list(tokens)
    for k in range(len(out) - 1):
        nxt = out[k + 1].text
        if out[k].text not in ("on", "upon") or k + 1 in taken or nxt in _ON_NOUNS:
            continue
        if len(nxt) >= 5 and nxt.endswith("ing"):
            done = nxt in _ARRIVING_OR_PASSING
            if done or out[k].text == "on":  # ("upon" is "after" in the tables already)
                out[k] = replace(out[k], text="after" if done else "when")
    return out


def _moments(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "the moment the gripper gets close to the basket, ..." -> "when the gripper gets close ..."."""
    taken = object_words([t.text for t in tokens])
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        # a clause opens at the start, after punctuation or a coordinator ("..., and the moment it ...")
        opens = k == 0 or tokens[k - 1].kind == "punct" or tokens[k - 1].text in _COORDINATORS
        if (
            opens
            and t.text == "the"
            and k + 2 < len(tokens)
            and tokens[k + 1].text in _MOMENTS
            and k + 1 not in taken
        ):
            j = k + 2 + (tokens[k + 2].text == "that")
            if j < len(tokens) and tokens[j].text in _SUBJECTS:
                out.append(Token("when", t.start, tokens[j - 1].end, "word"))
                k = j
                continue
        out.append(t)
        k += 1
    return out


def _as_subject(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "finish early as you approach the shelf", "slow down as the gripper nears the vase" -> "... when you
    approach ...": "as" before a subject, a verb and an object is "when" (but "as you go", "as it climbs",
    the other phrases of the tables, and "as you near the end", which is the end's, stay)."""
    table = _table()
    objects = object_words([t.text for t in tokens])
    out = list(tokens)
    for k in range(len(out) - 2):
        if out[k].text != "as" or not _subject_at(out, k + 1):
            continue
        if any(t.text == "as" for t in out[max(0, k - 3) : k]) or (k > 0 and out[k - 1].text == "well"):
            continue  # "as well as the bowl", "as fast as the train": a comparison
        words = [t.text for t in out[k : k + 6]]
        if any(tuple(words[:n]) in table for n in range(2, len(words) + 1)):
            continue  # "as you go along", "as it rises": a phrase of its own
        end = next((j for j in range(k, len(out)) if out[j].kind == "punct"), len(out))
        if objects.intersection(range(k + 2, end)):  # "as you near the end" stays the profile's end
            out[k] = replace(out[k], text="when")
    return out


def _subject_at(tokens: Sequence[Token], k: int) -> bool:
    """Does a subject start at ``tokens[k]``: a pronoun, or the robot or its path ("the gripper")?"""
    if tokens[k].text in _AS_PRONOUNS:
        return True
    return (
        tokens[k].text in ("the", "your", "its")
        and k + 1 < len(tokens)
        and tokens[k + 1].text in _MOVING_NOUNS
    )


def _up_to(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "up to the toaster, keep it slow" -> "until the toaster, ...": "up to" before a noun phrase (not a
    number: "up to 10 cm" is a bound) is a time on the path."""
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        up_to = t.text == "up" and k + 2 < len(tokens) and tokens[k + 1].text == "to"
        opens = k == 0 or tokens[k - 1].kind == "punct" or tokens[k - 1].text in ("and", "but", "then")
        if (
            up_to and opens and tokens[k + 2].text in _DETERMINERS_AFTER_UP_TO
        ):  # ("go up to the shelf": a move)
            out.append(Token("until", t.start, tokens[k + 1].end, "word"))
            k += 2
            continue
        out.append(t)
        k += 1
    return out


def _precise_places(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "finish right at the teddy bear", "end exactly beside the toaster" -> "finish at ...", "end beside
    ...": after a verb of ending or being, "right" / "exactly" / "just" before a place only says how
    precisely (it is no direction)."""
    out: list[Token] = []
    for k, t in enumerate(tokens):
        if (
            t.text in _PRECISELY
            and 0 < k < len(tokens) - 1
            and tokens[k - 1].text in _ENDING_OR_BEING
            and tokens[k + 1].text in _PLACE_WORDS
        ):
            continue
        out.append(t)
    return out


_Rule = Callable[[list[Token], _ObjectWords], list[Token]]
#: the rules in the order they run (each sees the tokens the one before it left)
_RULES: tuple[_Rule, ...] = (*REASON_RULES, *MATH_RULES, *CHAT_RULES, *MAIL_RULES, *TERSE_RULES, *ROS_RULES,
                             *SPEC_RULES, *POLITE_RULES,
                             *VOICE_RULES, _moments,
                             _as_subject, _up_to, _on_doing, _over_verbs,
                             _owner_spaces, _particle_verbs, _more_units, _at_or, _precise_places,
                             *EDIT_RULES, *GOAL_RULES)  # fmt: skip


def normalise(
    tokens: Sequence[Token], object_words: Callable[[Sequence[str]], set[int]], grounder: Any = None
) -> list[Token]:
    """The tokens with the constructions of the module docstring rewritten, after their misspelt words
    of the vocabulary are corrected (:mod:`.spelling`).

    Args:
        tokens: an instruction's tokens (:func:`gelato.language.tokens.tokenize`).
        object_words: indices of the words (of the given list) that belong to scene object names, which
            no rule rewrites (and which tell a possessive's owner: "the wine glass's airspace").
        grounder: the scene's grounder, whose misspelt object words are never read as other words.
    """
    found: dict[tuple[str, ...], set[int]] = {}  # most rules change nothing: find the names once

    def known(words: Sequence[str]) -> set[int]:
        key = tuple(words)
        if key not in found:
            found[key] = object_words(words)
        return found[key]

    out = correct_spelling(tokens, known, grounder)
    for rule in _RULES:
        out = rule(out, known)
    return out
