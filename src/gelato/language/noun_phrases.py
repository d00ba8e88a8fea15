"""Noun phrases of a clause: the :class:`Mention` of an object and how one is read from tagged items.

A noun phrase is determiners, then a pronoun or plain words and object names. A region noun before its
object ("the *vicinity* of the mug") and a noun before a speed word name no object; "the path" and
"a point" are vague, naming an object only when the scene has one so called, and so is the robot's own
tool as a subject ("once the tool comes within 3 cm of the reel", "bring the tool to a halt", "the tool
must stay below 1.2 m"); "it" before a verb and an object ("once it comes within 3 cm of the reel") is the
robot, no object.

**Only a noun heads a noun phrase** (:func:`cannot_head`): a number word ("over *five* periods"), the
-ing form of a verb ("on *reaching* the goal"), a preposition or particle ("brush *against* the plant")
is no object in the scene's absence of one so called — such a phrase is ``vague`` and ``nonnoun``, and a
locative before it has no object ("spread *over* five periods" is over nothing); a quantity of the motion
("the *acceleration* should be ...", "the *timing*") and the ground ("the *floor*", "ground level": the
plane z = 0, read by the bounds) are nouns that name no object either (``vague``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from gelato.language.amounts import NUMBER_WORDS
from gelato.language.function_words import ING_NOUNS, MOVERS
from gelato.language.lexicon import REGION_NOUNS, Action
from gelato.language.tagging import Item

__all__ = ["Mention", "cannot_head"]

#: the path itself, never an object unless the scene has one by that name
_PATH_NOUNS = frozenset(
    ["path", "trajectory", "route", "motion", "movement", "way", "point", "points", "spot"]
)
#: verbs after which "the gripper" is a subject ("once the gripper is near the vise"), not an object
_SUBJECT_VERBS = frozenset(["is", "are", "was", "has", "have", "gets", "got", "comes", "came", "goes",
                            "went", "moves", "reaches", "reached", "passes", "passed", "nears", "arrives",
                            "arrived", "approaches", "clears", "cleared", "will", "should"])  # fmt: skip
#: words no object name is made of when the scene has none so called: modal and plain verbs ("no part of
#: the path *may lie* above ...", "all motion has to *happen* in ..."), fixed nouns of a state ("at a
#: *standstill*") and adjectives before an amount ("a *good* 25 cm")
_NOT_NOUNS = frozenset(["may", "might", "must", "can", "could", "should", "would", "shall", "will",
                        "happen", "happens", "occur", "occurs", "lie", "lies", "be", "remain", "remains",
                        "standstill", "good", "full", "whole", "solid", "generous", "safe", "further",
                        "extra", "more"])  # fmt: skip
#: prepositions, particles and negations, which head no noun phrase ("brush *against* the plant", "stay *no*
#: higher than 1.2 m")
_PARTICLE_WORDS = frozenset(
    [
        "against",
        "out",
        "off",
        "away",
        "apart",
        "aside",
        "up",
        "down",
        "onto",
        "upon",
        "into",
        "over",
        "through",
        "throughout",
        "along",
        "about",
        "around",
        "back",
        "forth",
        "onward",
        "onwards",
        "outward",
        "outwards",
        "inward",
        "inwards",
        "no",
        "not",
        "never",
    ]
)
#: quantities of the motion and the ground: nouns, but of no object unless the scene has one so called
_QUANTITY_NOUNS = frozenset(["acceleration", "deceleration", "accel", "decel", "jerk", "timing", "tempo",
                             "rate", "speed", "velocity", "pace", "height", "altitude", "elevation",
                             "amplitude", "frequency", "curvature", "profile", "floor", "ground",
                             "level", "half", "halfspace", "side"])  # fmt: skip
#: modals and verbs after which the robot's tool is the subject ("the tool *must* stay below 1.2 m")
_MODALS = frozenset(["must", "can", "could", "may", "might", "shall", "would", "needs", "need", "ought",
                     "stays", "remains", "keeps", "does", "doesn't", "mustn't", "shouldn't", "can't",
                     "cannot", "won't", "never"])  # fmt: skip
_DEICTIC_DETERMINERS = frozenset(["this", "that", "these", "those"])
_SPEED_WORDS = frozenset(["speed", "pace", "velocity", "the speed", "the pace", "your speed"])


@dataclass
class Mention:
    """An object reference: exact ``names``, a noun ``phrase`` still to ground, or an ``anaphor``."""

    phrase: tuple[str, ...] = ()
    names: list[str] | None = None
    anaphor: str | None = None  #: "one" (it, there) or "all" (them)
    word: str = ""  #: the pronoun as written
    plural: bool = False
    anchored: bool = True  #: after a preposition or verb (False: a bare phrase opening the clause)
    definite: bool = True  #: an exact name, or introduced by a determiner ("the ...")
    start: int = 0
    end: int = 0
    cue: str = ""  #: the preposition or verb that introduced it ("next to", "at", "approach")
    soft: bool = False  #: after "with" / "for" / "about": not naming an object is no error
    span: tuple[int, int] | None = None  #: characters of the cue and the phrase in the instruction
    vague: bool = False  #: "the trajectory", "a point": names no object unless the scene has one
    nonnoun: bool = False  #: headed by no noun ("five", "reaching", "against"): no object slot at all

    def text(self) -> str:
        return " ".join(self.phrase) if self.phrase else (self.anaphor or "")


def _noun_phrase(items: Sequence[Item], k: int, anchored: bool) -> tuple[Mention | None, int]:
    """The noun phrase starting at ``items[k]`` -> (mention or None, index after it)."""
    plural = False
    deictic = ""
    start = items[k].start if k < len(items) else 0
    while k < len(items) and items[k].category == "determiner":
        plural = plural or bool(items[k].value)
        deictic = items[k].text if items[k].text in _DEICTIC_DETERMINERS else deictic
        k += 1
    if k < len(items) and items[k].category == "anaphor":
        if _subject_pronoun(items, k):
            return None, k + 1  # "once it comes within 3 cm of the reel": the robot, no object
        kind = str(items[k].value)
        return Mention(anaphor=kind, word=items[k].text, start=start, end=items[k].end), k + 1
    words: list[str] = []
    names: list[str] = []
    subject = False
    if anchored and k < len(items) and items[k].category == "filler" and items[k].text.startswith("the "):
        words.extend(items[k].text.split()[1:])  # "near the robot": a noun phrase in an object slot
        k += 1
        # "until the gripper is past the glass": the robot as the subject of a verb, no object
        subject = k < len(items) and items[k].text.split()[0] in _SUBJECT_VERBS
    while k < len(items) and items[k].category in ("word", "object", "filler"):
        verb = items[k].text in _SUBJECT_VERBS or items[k].text in _MODALS
        if words and not names and verb and _mover(words):
            subject = True  # "once the tool comes within 3 cm of the reel": the robot, the subject
            break
        if items[k].category == "filler":
            break  # (a filler verb ends the phrase: "the allowed area | is ...")
        if items[k].category == "object":
            names.append(str(items[k].value))
        else:
            words.append(items[k].text)
        k += 1
    end = items[k - 1].end if k > 0 else start
    following = items[k] if k < len(items) else None
    if words and not names and not anchored and _mover(words):
        subject = True  # "the tool must stay below 1.2 m", "keep the hand above 0.9 m": the robot's own
    if words and not names and following is not None and following.category == "halt" and _mover(words):
        subject = True  # "bring the tool to a halt": what halts is the robot
    if words and not names and following is not None:
        if words[-1] in REGION_NOUNS and (following.category in ("cue", "time") or _weak(following)):
            return None, k  # "the vicinity of the mug": the object follows
        if following.category == "filler" and following.text in _SPEED_WORDS:
            return Mention(phrase=tuple(words), anchored=False, definite=False, start=start, end=end), k
    if names:
        return Mention(
            phrase=tuple(words) or (names[0],),
            names=names[:1],
            plural=plural,
            anchored=anchored,
            start=start,
            end=end,
        ), k
    if words:
        mention = Mention(phrase=tuple(words), plural=plural, anchored=anchored, start=start, end=end)
        # "the height of the trajectory", "at a point 10 cm left": the path itself or a place, unless
        # the scene has such an object
        head = words[-1].removesuffix("'s")  # "the path's end"
        mention.nonnoun = all(cannot_head(w) for w in words)
        mention.vague = (
            head in _PATH_NOUNS
            or head in REGION_NOUNS
            or head in _QUANTITY_NOUNS
            or subject
            or mention.nonnoun
            or _no_noun(words)
        )
        return mention, k
    if deictic and anchored:  # "avoid that"; at a clause's start "that" is a conjunction ("... that you")
        kind = "all" if deictic in ("these", "those") else "one"
        return Mention(anaphor=kind, word=deictic, start=start, end=end), k
    return None, k


#: adverbs of degree and manner that stand where an object could ("slow down by roughly a quarter")
_ADVERBS = frozenset(
    ["roughly", "approximately", "about", "around", "nearly", "almost", "slightly", "barely", "exactly",
     "precisely", "gently", "smoothly", "quickly", "slowly", "carefully", "really", "fairly", "quite",
     "somewhat", "mostly", "just", "only", "even", "also", "again", "further", "still"]
)  # fmt: skip


def cannot_head(word: str) -> bool:
    """Can ``word`` not be the head of a noun phrase: a number (word), the -ing form of a verb, a
    preposition or particle, an adverb of degree or manner? (The scene may still have an object so
    called: the phrase is then grounded.)"""
    if word in NUMBER_WORDS or word in _PARTICLE_WORDS or word in _ADVERBS:
        return True
    if word.replace(".", "", 1).isdigit():
        return True
    return len(word) >= 5 and word.endswith("ing") and word not in ING_NOUNS


def _no_noun(words: Sequence[str]) -> bool:
    """Are the words no noun phrase: a verb or a fixed word (:data:`_NOT_NOUNS`)?"""
    return any(w in _NOT_NOUNS for w in words)


def _mover(words: Sequence[str]) -> bool:
    """Do the words name what moves along the path ("tool", "end effector": the robot's own)?"""
    return "the " + " ".join(words) in MOVERS


def _subject_pronoun(items: Sequence[Item], k: int) -> bool:
    """Is the pronoun ``items[k]`` the robot as the subject of a verb, before the object the clause is
    about ("once *it* comes within 3 cm of the reel", "when it gets near the vase")?"""
    if items[k].text != "it" or k + 1 >= len(items) or items[k + 1].text.split()[0] not in _SUBJECT_VERBS:
        return False
    return any(it.category == "object" for it in items[k + 2 :])


def _weak(item: Item) -> bool:
    return item.category == "action" and isinstance(item.value, Action) and item.value.kind == "weak"


def _word_before(items: Sequence[Item], k: int) -> str:
    """The preposition before an object name, past its determiners ("in *the* basket" -> "in")."""
    j = k - 1
    while j >= 0 and items[j].category == "determiner":
        j -= 1
    return items[j].text if j >= 0 and items[j].category in ("filler", "cue") else ""
