"""One clause's grammar: read its tagged words as actions, objects, amounts and modifiers.

Words are tagged first (:mod:`gelato.language.tagging`: names, amounts, lexicon phrases) and noun
phrases read by :mod:`gelato.language.noun_phrases`. Reading the tags:

- **actions** follow the lexicon's kinds: strong and transitive verbs act; a locative ("near")
  acts only when nothing stronger does and never inside a "when/while" clause; a manner adverb adds a
  speed change; "avoid" next to another action negates it ("avoid coming close").
- **objects** are noun phrases after a preposition or a transitive verb ("from *the vase*"), a
  pronoun there ("from *it*"), or, at the very start of a verbless clause, a bare noun phrase
  ("..., and *the glass*") that takes the previous clause's verb.
- **modifiers**: intensity, negation and "too" (both invert the change), emphasis and hedges
  (importance), and each amount with the bound word before it ("at least 0.2 m").
- **whole-path words**: the ends of the path ("the goal", "end", "towards the end"), a time on it
  ("after", "before"), a speed profile ("constant", "gradually"), coming to rest ("to a stop") and
  durations ("for a few seconds") are collected apart; they are never objects.
- **participle clauses** ("go to the front *decelerating to 0 speed*", "go left *accelerating all
  the way*") are clauses of their own (:func:`split_participles`): each states its own change, and
  one whose verb no table knows is reported, never dropped. "accelerating" / "decelerating" with no
  object are a speed profile over the path; a zero speed ("to 0 speed", "to 0 m/s") is coming to rest.
- **no noun is an object by accident**: a region noun before its object ("in close *vicinity* of
  the mug", "the *area* around the vase") is skipped, a noun before a speed word ("at a *moderate*
  speed") is content, and a noun after "with", "for" or "about" that names no object is reported
  instead of stopping the parse.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from gelato.language.amounts import Amount
from gelato.language.function_words import ING_NOUNS, MOVERS
from gelato.language.grounding import Grounder
from gelato.language.lexicon import EDIT_CATEGORIES, SUBORDINATORS, UNSUPPORTED, Action
from gelato.language.noun_phrases import _SPEED_WORDS, Mention, _noun_phrase, _word_before
from gelato.language.tagging import Item, find_names, tag
from gelato.language.tokens import Segment, Token

__all__ = ["Clause", "Item", "Mention", "analyse_segment", "find_names", "split_participles", "tag"]

#: an action phrase ending in one of these opens a noun phrase ("away from the vase")
_PREPOSITIONS = frozenset(["from", "of", "to", "into", "with", "toward", "towards"])
#: fillers that are verbs: with one, a lone locative is a change ("go near the vase")
_VERBS = frozenset(["go", "going", "stay", "staying", "keep", "keeping", "get", "getting", "come", "coming",
                    "move", "moving", "pass", "walk", "walking", "drive", "driving", "fly", "flying", "head",
                    "heading", "travel", "remain", "be", "is", "are", "am", "you're", "let", "proceed",
                    "maintain", "maintaining",
                    "continue", "bring", "shift", "push", "steer", "stays", "moves", "goes"])  # fmt: skip
_DIRECTIONAL = frozenset(["toward", "towards", "go to", "move to", "head to", "head for", "head towards",
                          "come to", "in the direction of", "in the general direction of", "get to",
                          "getting to", "make your way to"])  # fmt: skip
_PASSING = frozenset(["pass", "passing", "passes", "go past", "going past", "go by", "going by", "pass by",
                      "passing by", "get past"])  # fmt: skip
#: what may precede a bare noun phrase that opens a clause ("especially the vase")
_PREFIX = frozenset(["filler", "emphasis", "hedge", "intensity"])
#: comparatives: an amount without a bound next to them is a change ("10 cm closer"), not a limit
_COMPARATIVES = frozenset(
    ["closer", "nearer", "further", "farther", "further away", "farther away", "more closely"]
)


@dataclass
class Clause:
    """What one clause says, before the discourse (previous clauses) is taken into account."""

    segment: Segment
    connective: str
    actions: list[Action] = field(default_factory=list)
    action_phrases: list[str] = field(default_factory=list)
    action_intensity: list[float | None] = field(default_factory=list)  #: bound intensity per action
    mentions: list[Mention] = field(default_factory=list)
    amounts: list[tuple[Amount, str | None, str, str]] = field(default_factory=list)
    intensity: float | None = None
    negations: int = 0
    too: bool = False
    emphasis: bool = False
    hedge: bool = False
    has_verb: bool = False  #: a verb ("go", "stay", "keep") or a non-locative action is present
    locative_only: bool = False  #: the only change is a locative and no verb: "Near the vase, ..."
    unsupported: str | None = None
    unsupported_phrase: str = ""
    content: list[str] = field(default_factory=list)
    action_starts: list[int] = field(default_factory=list)  #: word index of each action
    ends: list[str] = field(default_factory=list)  #: "start" / "goal" / "both", in order
    time: str | None = None  #: "after" / "before" (a time on the path: "after reaching the goal")
    profile: list[str] = field(default_factory=list)  #: constant / gradual / accelerate / decelerate
    halt: bool = False  #: "to a stop", "come to rest"
    duration: bool = False  #: "for a few seconds", "3 s"
    speed_word: bool = False  #: "speed", "velocity" or "pace" is named
    unknown_head: str | None = None  #: a participle clause's verb that no table knows ("frobnicating")
    head: str = ""  #: a participle clause's -ing form ("decelerating")
    ends_from: int | None = None  #: where a clause naming its end of the path began ("At the end, ...")
    items: list[Item] = field(default_factory=list)  #: the tagged words (read again by edit_clauses)
    words: list[str] = field(default_factory=list)  #: the clause's words (punctuation other than % dropped)
    marks: list[int] = field(default_factory=list)  #: indices into ``items`` of the words of issue #21

    def marked(self, *categories: str) -> list[Item]:
        """The clause's words of the edits of issue #21 in these categories ("stop", "turn", ...)."""
        return [self.items[k] for k in self.marks if self.items[k].category in categories]

    @property
    def participle(self) -> bool:
        """Split off the clause before it at a participle ("... decelerating to 0 speed")."""
        return self.segment.participle

    @property
    def inverted(self) -> bool:
        """Negated an odd number of times, or the change is called excessive ("too close")."""
        return self.negations % 2 == 1 or self.too

    @property
    def subordinate(self) -> bool:
        return self.connective in SUBORDINATORS

    @property
    def modifiers_only(self) -> bool:
        return not (
            self.actions
            or self.mentions
            or self.amounts
            or self.content
            or self.unsupported
            or self.whole_path
        )

    @property
    def whole_path(self) -> bool:
        """The clause names an end of the path, a speed profile or coming to rest."""
        return bool(self.ends or self.profile or self.halt)

    def own_mention(self, index: int) -> Mention | None:
        """The mention right after action ``index`` and before the next action ("closer to *the bow*
        keeping a greater distance from *the briard*"), or None."""
        if index >= len(self.action_starts):
            return None
        start = self.action_starts[index]
        later = [s for s in self.action_starts if s > start]
        stop = min(later) if later else None
        for m in self.mentions:
            if m.start > start and (stop is None or m.start < stop):
                return m
        return None


def _resolve_actions(
    clause: Clause, found: list[tuple[Action, str, int, bool]], intensities: list[tuple[int, float]]
) -> None:
    """Choose the clause's actions (see the module docstring) and bind each intensity word to the
    action it stands next to: the next one, else the one before ("approach it very slowly")."""
    negators = [f for f in found if f[0].negator]
    others = [f for f in found if not f[0].negator]
    # "avoid coming close to", "avoid going near": the action between "avoid" and its object is what is
    # avoided; one after the object says how ("avoid the sofa carefully": farther, and slowly)
    if negators:
        at = negators[0][2]
        objects = [m.start for m in clause.mentions if m.start > at]
        until = min(objects) if objects else None
        if any(at < f[2] and (until is None or f[2] < until) for f in others):
            clause.negations += 1
            found = others
    # else "approach the mug avoiding the vase": "avoid" is a change of its own, with its own object
    strong = [f for f in found if f[0].kind in ("strong", "direct")]
    # a locative acts only with its own object: "it might fall over" is no "above"; but with an
    # amount a vertical one is a direction ("go left by 0.2 and above by 0.2": up by 0.2)
    measured = any(a.kind in ("length", "bare") for a, *_ in clause.amounts)
    weak = [
        f
        for f in found
        if f[0].kind == "weak" and (f[3] or f[0].type == "distance" or (f[0].type != "speed" and measured))
    ]
    adverbs = [f for f in found if f[0].kind == "adverb"]
    nouns = [f for f in found if f[0].kind == "noun"]
    if clause.subordinate:
        weak = []  # "when passing near the X": a place, not a change
        # "when approaching the toaster", "if you get to the vase": the verb's object is the place too
        strong = [f for f in strong if not (f[0].kind == "direct" and f[0].type == "distance" and f[3])]
    # "slowly near the vase": a manner, then a place; but "towards the door slowly": a way to go
    # vertical locatives are constraints of their own: "pass over the bowl slowly" -> above + slower
    directional = [f for f in weak if f[3] and (f[1] in _DIRECTIONAL or f[0].type in ("above", "below"))]
    primary = strong or directional[:1] or nouns[:1] or adverbs[:1] or weak[:1]
    clause.locative_only = bool(primary) and not (
        strong or nouns or adverbs or clause.has_verb or clause.inverted
    )
    clause.locative_only &= not any(f[1] in _DIRECTIONAL for f in directional)
    chosen = primary + [f for f in adverbs if f not in primary]
    factored = [f for f in chosen if f[0].type == "speed" and f[0].factor is not None]
    if factored:  # "slow down to half speed": the stated factor decides the speed change
        chosen = [f for f in chosen if f[0].type != "speed" or f is factored[0]]
    if len(chosen) > 1 and not clause.mentions:
        # "much further to the left": a distance word with no object only grades the other change
        chosen = [f for f in chosen if f[0].type != "distance"] or chosen
    bound: dict[int, float] = {}
    for k, value in intensities:
        after = [f[2] for f in chosen if f[2] > k]
        before = [f[2] for f in chosen if f[2] < k]
        target = min(after) if after else (max(before) if before else None)
        if target is not None:
            bound.setdefault(target, value)
    seen = set()
    for action, phrase, k, _ in sorted(chosen, key=lambda f: chosen.index(f)):
        key = (action.type, action.direction)
        if key not in seen:
            seen.add(key)
            clause.actions.append(action)
            clause.action_phrases.append(phrase)
            clause.action_intensity.append(bound.get(k))
            clause.action_starts.append(k)  # an item index for now; analyse_segment makes it a word index


#: prepositions whose noun phrase is often no object at all ("with the gripper open", "for now")
_SOFT_CUES = frozenset(["with", "for", "about"])
#: a start verb before "to" or an "-ing" form only says a change begins ("start moving left")
_ASPECT_VERBS = frozenset(["start", "starts", "starting", "begin", "begins", "start off", "starting off"])


#: verbs of setting out: the start of the path ("move off slowly") unless they go somewhere
_DEPARTING = frozenset(["set off", "sets off", "setting off", "move off", "moving off", "moves off",
                        "get going", "getting going"])  # fmt: skip


def _a_place_or_move(item: Item) -> bool:
    """An object, or a move that is no speed ("towards", "left"), after a verb of setting out."""
    if item.category == "object":
        return True
    return item.category == "action" and isinstance(item.value, Action) and item.value.type != "speed"


def _end(clause: Clause, items: Sequence[Item], k: int) -> None:
    nxt = items[k + 1] if k + 1 < len(items) else None
    aspect = (
        items[k].text in _ASPECT_VERBS
        and nxt is not None
        and (nxt.text == "to" or nxt.text.split()[0].endswith("ing"))
    )
    if aspect:  # "start moving left", "begin to slow down": the change itself, everywhere
        clause.has_verb = True
    elif items[k].text in _DEPARTING and any(_a_place_or_move(it) for it in items[k + 1 :]):
        clause.has_verb = True  # "set off towards the kettle": a move, not the start
    elif str(items[k].value) not in clause.ends:
        clause.ends.append(str(items[k].value))


def _profile(clause: Clause, items: Sequence[Item], k: int) -> None:
    clause.profile.append(str(items[k].value))


def _halt(clause: Clause, items: Sequence[Item], k: int) -> None:
    clause.halt = True


def _duration(clause: Clause, items: Sequence[Item], k: int) -> None:
    clause.duration = True


#: lexicon category -> what it notes on the clause (whole-path words, never objects)
_WHOLE_PATH = {"end": _end, "profile": _profile, "halt": _halt, "duration": _duration}


def _speed_from_amounts(items: Sequence[Item], found: list[tuple[Action, str, int, bool]]) -> None:
    """ "at 80 % of the speed", "triple the speed": a percentage or factor of the speed is a change."""
    if any(f[0].type == "speed" for f in found):
        return
    for k, item in enumerate(items):
        if item.category != "amount" or not isinstance(item.value, Amount):
            continue
        if item.value.kind not in ("percent", "factor") or item.value.value <= 0:
            continue
        following = {it.text for it in items[k + 1 : k + 4]}
        if following & _SPEED_WORDS:
            direction = "faster" if item.value.value > 1 else "slower"
            found.append((Action("speed", direction, "strong"), "", k, False))
            return


def _unknown_verb(items: Sequence[Item], k: int) -> bool:
    """Is ``items[k]`` a word no table knows before a determiner ("wibble *the* vase", "polish the mug"):
    a verb, never a noun phrase's first word (so the clause is reported, not read as a place)?"""
    nxt = items[k + 1] if k + 1 < len(items) else None
    return items[k].category == "word" and nxt is not None and nxt.category == "determiner"


def analyse_segment(segment: Segment, grounder: Grounder) -> Clause:
    """Read one clause (grounding of noun phrases is left to the discourse step)."""
    tokens: Sequence[Token] = [t for t in segment.tokens if t.kind != "punct" or t.text == "%"]
    words = [t.text for t in tokens]
    items = _mover_beneath(tag(words, grounder))
    clause = Clause(segment=segment, connective=segment.connective, items=list(items), words=words)
    found: list[tuple[Action, str, int, bool]] = []  # action, phrase, item index, object follows
    intensities: list[tuple[int, float]] = []
    zeros: list[int] = []  # indices into clause.amounts of zero speeds ("to 0 speed")
    k = 0
    while k < len(items):
        item = items[k]
        cat = item.category
        if segment.participle and cat == "word" and (k == 0 or (k == 1 and _is_adverb(items[0]))):
            # "frobnicating the zibble": a verb no table knows; what follows is about it
            clause.unknown_head = item.text
            clause.content.append(item.text)
            k += 1
            continue
        if cat == "action":
            assert isinstance(item.value, Action)
            clause.has_verb |= item.text.split()[0] in _VERBS  # "come to within 5 cm of": not a place
            if item.value.kind in ("direct", "weak") or item.text.split()[-1] in _PREPOSITIONS:
                mention, nxt = _noun_phrase(items, k + 1, anchored=True)
                if mention is not None and mention.nonnoun and item.value.kind == "weak":
                    k += 1  # "spread over five periods": no place, and no "up" either
                    continue
                found.append((item.value, item.text, k, mention is not None))
                if mention:
                    mention.cue = item.text
                    clause.mentions.append(mention)
                k = nxt
                continue
            found.append((item.value, item.text, k, False))
        elif cat in ("cue", "object", "time"):
            clause.has_verb |= item.text in _PASSING
            if cat == "time" and clause.time is None:
                clause.time = str(item.value)
            mention, nxt = _noun_phrase(items, k if cat == "object" else k + 1, anchored=True)
            if mention:
                mention.cue = item.text if cat != "object" else _word_before(items, k)
                mention.soft = item.text in _SOFT_CUES
                if mention.end > item.start:
                    mention.span = (tokens[item.start].start, tokens[mention.end - 1].end)
                clause.mentions.append(mention)
                k = max(nxt, k + 1)
                continue
        elif (
            cat in ("determiner", "word")
            and all(it.category in _PREFIX for it in items[:k])
            and not _unknown_verb(items, k)
        ):
            # a bare noun phrase opening the clause: "(and) the glass", "(avoid the vase and) glass"
            mention, nxt = _noun_phrase(items, k, anchored=False)
            if mention:
                mention.definite = cat == "determiner"
                clause.mentions.append(mention)
                k = max(nxt, k + 1)
                continue
            if cat == "word":
                clause.content.append(item.text)
        elif cat == "anaphor":
            if item.text == "there":  # "slow down there": a place, wherever it stands
                clause.mentions.append(
                    Mention(anaphor=str(item.value), word=item.text, start=item.start, end=item.end)
                )
        elif cat == "amount" and isinstance(item.value, Amount) and item.value.kind == "duration":
            clause.duration = True
        elif cat == "amount":
            assert isinstance(item.value, Amount)
            before = items[k - 1] if k > 0 else None
            after = items[k + 1] if k + 1 < len(items) else None
            b = k - 1
            while b > 0 and items[b].text in ("a", "an"):  # "within a 10 cm radius"
                b -= 1
            bound = str(items[b].value) if b >= 0 and items[b].category == "bound" else None
            bound = bound or item.value.bound  # "30 cm or more"
            if _zero_speed(items, k):
                zeros.append(len(clause.amounts))
            clause.amounts.append(
                (item.value, bound, before.text if before else "", after.text if after else "")
            )
        elif cat == "bound":
            no_number = k + 1 >= len(items) or items[k + 1].category != "amount"
            if no_number and item.text in ("closer than", "nearer than"):
                # "closer than the vase": a comparison without a number is a plain direction
                found.append((Action("distance", "closer", "strong"), item.text, k, False))
        elif cat == "intensity":
            intensities.append((k, float(item.value)))  # type: ignore[arg-type]
            if clause.intensity is None:
                clause.intensity = float(item.value)  # type: ignore[arg-type]
        elif cat == "negation":
            clause.negations += 1
        elif cat == "too":
            clause.too = True
        elif cat == "emphasis":
            clause.emphasis = True
        elif cat == "hedge":
            clause.hedge = True
        elif cat in _WHOLE_PATH:
            _WHOLE_PATH[cat](clause, items, k)
        elif cat in EDIT_CATEGORIES:  # read by gelato.language.edit_clauses
            clause.marks.append(k)
        elif cat == "unsupported":
            if clause.unsupported is None:
                clause.unsupported = str(item.value)
                clause.unsupported_phrase = item.text
        elif cat == "word":
            clause.content.append(item.text)
        elif cat == "filler" and item.text in _VERBS:
            clause.has_verb = True
        elif cat == "filler" and item.text in _SPEED_WORDS:
            clause.speed_word = True
        k += 1
    if segment.participle:
        clause.head = next((w for w in words[:2] if w.endswith("ing")), words[0])
    _speed_from_amounts(items, found)
    if zeros and (clause.speed_word or any(f[0].type == "speed" for f in found)):
        # "decelerating to 0 speed", "slow down to 0 m/s": coming to rest, not a speed of 0
        clause.halt = True
        clause.amounts = [a for i, a in enumerate(clause.amounts) if i not in zeros]
    if not clause.mentions and (
        any(f[1] in _GRADUAL_PARTICIPLES for f in found) or _changing_all_the_way(clause, items, found)
    ):
        # "go right accelerating all the way", "pick up speed the whole way": the speed changes along
        # the path, a profile
        clause.profile.append("gradual")
    _resolve_actions(clause, found, intensities)
    clause.action_starts = [items[k].start for k in clause.action_starts]
    _drop_repeated_anaphors(clause)
    _drop_path_pronoun(clause)
    lengths = [(a, bound) for a, bound, _, _ in clause.amounts if a.kind in ("length", "bare")]
    objects = [m for m in clause.mentions if m.names or m.anaphor or m.anchored or m.definite]
    if not clause.actions and objects and lengths and not clause.subordinate:
        # "keep 20 cm from the drill", "stay within 0.3 of the mug": a distance with a limit
        # (but "slow down when within 10 cm of the vase" says where the slow-down applies)
        direction = "closer" if lengths[0][1] == "max" else "farther"
        clause.actions.append(Action("distance", direction, "strong"))
        clause.action_phrases.append("")
        clause.action_intensity.append(clause.intensity)
        clause.action_starts.append(0)
    return clause


#: categories of issue #21 whose -ing words open a participle clause ("go up | zigzagging")
EDIT_HEADS = ("stop", "turn", "slope", "pattern", "smoothing")

#: participles that say where the change before them applies ("slow down *approaching* the vase",
#: "go faster *leaving* the mug"): with an object and an open change, a place like "when ..."
PLACE_PARTICIPLES = frozenset(["approaching", "nearing", "reaching", "leaving", "passing", "crossing",
                               "arriving", "getting", "coming", "going", "moving"])  # fmt: skip
#: participles of verbs that say the speed keeps changing: without an object, a speed profile
_GRADUAL_PARTICIPLES = frozenset(["accelerating", "decelerating"])
#: words before a zero that make it the speed reached ("to 0 speed", "until 0 m/s")
_TO_ZERO = frozenset(["to", "until", "till"])


#: verbs of a speed that keeps changing, with "the whole way" a profile ("speed up all the way")
_CHANGING_SPEED = frozenset(["accelerate", "speed up", "speeding up", "pick up speed", "picking up speed",
                             "gain speed", "gaining speed", "build up speed", "building up speed",
                             "decelerate", "slow down", "slowing down", "lose speed", "losing speed",
                             "increase the speed", "increasing the speed", "increase speed",
                             "increasing speed", "reduce the speed", "reducing the speed", "reduce speed",
                             "reducing speed", "decrease the speed", "decreasing the speed",
                             "decrease speed", "decreasing speed"])  # fmt: skip
#: words of the whole path as a way travelled ("the whole way", "all along"; not "throughout", which
#: says everywhere: "go faster throughout" is one faster speed)
_ALL_THE_WAY = frozenset(["the whole way", "all the way", "the entire way", "all along", "along the way",
                          "from start to finish", "from start to end", "from beginning to end",
                          "from the start to the end", "from the beginning to the end",
                          "all the way to the end", "all the way to the goal", "right to the end",
                          "to the very end"])  # fmt: skip


#: verbs between an object and a locative of the robot ("let the toolbox *be* underneath the gripper")
_BEING = frozenset(["be", "is", "are", "get", "gets", "end up", "ends up", "stay", "stays", "remain",
                    "remains", "lie", "lies", "sit", "sits", "should", "must", "will", "can",
                    "may"])  # fmt: skip


def _mover_beneath(items: list[Item]) -> list[Item]:
    """ "never let the toolbox be underneath the gripper": an object under (over) the robot is the robot over
    (under) the object — the locative turned round and put before the object, the robot dropped."""
    if len(items) < 3 or items[-1].category != "filler":
        return items
    mover = 1 if items[-1].text in MOVERS else 0
    if not mover and items[-2].category == "determiner" and f"the {items[-1].text}" in MOVERS:
        mover = 2  # "the end effector": "end effector" is a filler of its own
    loc = items[-1 - mover] if mover and len(items) > mover + 1 else None
    if loc is None or loc.category != "action" or not isinstance(loc.value, Action):
        return items
    if loc.value.type not in ("above", "below"):
        return items
    cut = len(items) - 1 - mover
    objects = [k for k, it in enumerate(items[:cut]) if it.category == "object"]
    if len(objects) != 1 or not all(_being(it) for it in items[objects[0] + 1 : cut]):
        return items
    first = objects[0]
    while first > 0 and items[first - 1].category == "determiner":
        first -= 1
    side = "above" if loc.value.type == "below" else "below"
    turned = Item("action", loc.start, loc.end, side, Action(side, None, "weak"))
    return [*items[:first], turned, *items[first:cut]]


def _being(item: Item) -> bool:
    """A verb of being there, a modal or a negation ("should never end up")."""
    return item.category == "negation" or (item.category == "filler" and item.text in _BEING)


def _changing_all_the_way(
    clause: Clause, items: Sequence[Item], found: Sequence[tuple[Action, str, int, bool]]
) -> bool:
    """ "pick up speed the whole way", "slow down all along": a verb of changing speed (with no factor
    or speed of its own) over the whole way is a speed profile, not one faster speed."""
    changing = [f for f in found if f[0].type == "speed" and f[1] in _CHANGING_SPEED]
    if not changing or any(f[0].factor is not None for f in found if f[0].type == "speed"):
        return False
    if any(a.kind in ("speed", "percent", "factor", "half") for a, *_ in clause.amounts):
        return False  # "slow down by 20 % all the way": one slower speed
    return any(it.category == "filler" and it.text in _ALL_THE_WAY for it in items)


def _zero_speed(items: Sequence[Item], k: int) -> bool:
    """Is the amount ``items[k]`` a zero speed reached ("to 0 speed", "to 0 m/s", "a speed of 0")?"""
    amount = items[k].value
    if not isinstance(amount, Amount) or amount.kind not in ("bare", "speed") or amount.value != 0:
        return False
    before = items[k - 1].text if k > 0 else ""
    nxt = items[k + 1].text if k + 1 < len(items) else ""
    of_speed = before == "of" and k > 1 and items[k - 2].text in _SPEED_WORDS  # "a speed of 0"
    return before in _TO_ZERO or of_speed or (nxt in _SPEED_WORDS and before != "by")


# -- participle clauses ------------------------------------------------------------------------
#: words in -ing that never open a participle clause: nouns and prepositions
_ING_NOUNS = ING_NOUNS
#: item categories after which an -ing word cannot open a clause ("the cutting board", "after
#: reaching", "without touching", "at least ...")
_NO_BREAK_BEFORE = frozenset(["determiner", "cue", "negation", "bound", "too", "time"])
#: fillers that take an -ing form or an object ("keep going", "be careful", "try slowing down")
_GOVERNING = _VERBS | frozenset(
    ["try", "trying", "like", "being", "do", "does", "doing", "have", "has", "having", "need", "needs",
     "want", "wants", "make", "can", "could", "would", "will", "should", "must", "ensure", "i'd", "i'm",
     "it's", "we're", "you'll", "you'd", "remember to", "sure", "in", "as", "than", "so"]
)  # fmt: skip
#: verbs of the ends of the path that take an -ing form ("start moving left", "finish slowing down")
_END_VERBS = _ASPECT_VERBS | frozenset(
    ["end", "ends", "finish", "finishes", "end up", "ends up", "finish up", "wind up", "winds up",
     "terminate", "terminates"]
)  # fmt: skip
#: item categories that state something (a part before a participle must hold one)
_STATING = frozenset(
    ["action", "object", "anaphor", "amount", "unsupported", "profile", "halt", *EDIT_CATEGORIES]
)
_HOLDING = frozenset([UNSUPPORTED["pause"], UNSUPPORTED["linger"]])  #: "wait accelerating"


def _is_head(item: Item) -> bool:
    """Can ``item`` be the -ing form that opens a participle clause?"""
    head = item.text.split()[0]
    if len(head) < 6 or not head.endswith("ing") or head in _ING_NOUNS:
        return False
    verb = item.category == "filler" and item.text in _VERBS  # "..., keeping a greater distance from"
    return item.category in ("action", "profile", "halt", "unsupported", "end", "word", *EDIT_HEADS) or verb
    # (cues such as "passing the vase" are read inside their clause)


def _is_adverb(item: Item) -> bool:
    """ "slowly", "gradually": before an -ing form, its adverb ("gradually accelerating")."""
    if item.category == "profile":
        return item.value == "gradual"
    return item.category == "action" and isinstance(item.value, Action) and item.value.kind == "adverb"


def _breaks_after(items: Sequence[Item], j: int) -> bool:
    """May a participle clause start right after ``items[j]`` ("go left | decelerating")?"""
    before = items[j]
    if before.category in _NO_BREAK_BEFORE or _is_adverb(before):
        return False
    if before.category == "word":  # after a noun phrase ("the mug avoiding ..."), not a verb ("quit ...")
        while j > 0 and items[j].category in ("word", "object"):
            j -= 1
        opener = items[j]
        return opener.category in ("determiner", "cue") or (
            opener.category == "action"
            and isinstance(opener.value, Action)
            and opener.value.kind in ("direct", "weak")
        )
    if before.category == "action":
        assert isinstance(before.value, Action)
        # "avoid hitting", "approach ...", "close to ...": the -ing form is the verb's object
        return not (
            before.value.kind in ("direct", "weak")
            or before.value.negator
            or before.text.split()[-1] in _PREPOSITIONS
        )
    if before.category == "filler":
        return before.text not in _GOVERNING
    if before.category == "end":
        return before.text not in _END_VERBS
    if before.category == "unsupported":
        return before.value not in _HOLDING
    if before.category == "anaphor" and before.text in ("the same", "same"):
        return False  # "keeping the same heading": after "the same", an -ing word is its noun
    # "stop accelerating", "exceed ...": the -ing form is the verb's object
    return before.category not in ("stop", "limit", "axis", "pattern_param")


def _participle_cut(items: Sequence[Item], first: int, k: int) -> int | None:
    """Where a participle clause headed by ``items[k]`` starts (``k``, or ``k - 1`` for its adverb:
    "go left | slowly decelerating"), if the part from ``first`` before it states something."""
    if not _is_head(items[k]):
        return None
    cut = k - 1 if k - 1 > first and _is_adverb(items[k - 1]) else k
    if not any(it.category in _STATING for it in items[first:cut]) or not _breaks_after(items, cut - 1):
        return None
    return cut


def split_participles(segment: Segment, grounder: Grounder) -> list[Segment]:
    """Split a clause at participles that open clauses of their own: "go to the front | decelerating
    to 0 speed", "go left | frobnicating the zibble". The part before each must state something; the
    parts after carry ``participle=True`` and no connective."""
    tokens = [t for t in segment.tokens if t.kind != "punct" or t.text == "%"]
    if not any(len(t.text) >= 6 and t.text.endswith("ing") for t in tokens[1:]):
        return [segment]
    items = tag([t.text for t in tokens], grounder)
    cuts = []
    first = 0
    for k in range(1, len(items)):
        cut = _participle_cut(items, first, k)
        if cut is not None:
            cuts.append(tokens[items[cut].start])
            first = cut
    if not cuts:
        return [segment]
    out = []
    rest = list(segment.tokens)
    connective, participle = segment.connective, segment.participle
    for token in cuts:
        i = rest.index(token)
        out.append(Segment(tuple(rest[:i]), connective, participle))
        rest, connective, participle = rest[i:], "", True
    out.append(Segment(tuple(rest), connective, participle))
    return out


def _drop_repeated_anaphors(clause: Clause) -> None:
    """ "pass the vase without touching it": a pronoun after an object of its own clause is that object."""
    kept: list[Mention] = []
    for m in clause.mentions:
        if m.anaphor and any(not k.anaphor for k in kept):
            continue
        kept.append(m)
    clause.mentions = kept


#: verbs whose pronoun object, before a speed profile, is the motion itself ("give it a ... profile")
_GIVING = frozenset(["give", "giving"])


def _drop_path_pronoun(clause: Clause) -> None:
    """ "give it a trapezoidal speed profile": the pronoun given a profile is the motion, not an object
    (but "give it a wide berth" keeps away from the object named before)."""
    if clause.profile:
        clause.mentions = [
            m for m in clause.mentions if not (m.anaphor and m.word == "it" and m.cue in _GIVING)
        ]


def is_comparative(phrase: str) -> bool:
    """True for comparative action phrases ("closer", "further away")."""
    return phrase in _COMPARATIVES
