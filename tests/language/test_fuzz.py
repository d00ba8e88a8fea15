"""Arbitrary text never crashes the parser: constraints, unsupported parts, or gelato's own error."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gelato.constraints import parse_constraints
from gelato.errors import GelatoError
from gelato.language import parse_instruction
from gelato.language.lexicon import phrase_table
from gelato.language.tokens import MAX_INSTRUCTION_CHARS

NAMES = ["red bowl", "blue bowl", "vase", "white mug", "black and gold garden spider"]
#: names made of whole-path words: a full name is an object, never "the goal" or "the start"
PATH_NAMES = ["soccer goal", "end table", "starting block", "stop sign", "finish line", "area rug"]
WORDS = sorted({" ".join(p) for p in phrase_table()} | {"the", "and", "10", "cm", "%", ",", ".", *NAMES})
#: the lexicon's words plus amounts with every unit kind, sentence marks and time words
MIXED = sorted(
    set(WORDS)
    | {"m/s", "0.2", "15 cm/s", "3 s", "2 min", "90 degrees", "30%", "twice", ";", "!", "?", "after",
       "before", "once", "then", *PATH_NAMES}
)  # fmt: skip


def _check(text: str, names: list[str] = NAMES) -> None:
    try:
        out = parse_instruction(text, names)
    except GelatoError:
        return
    assert set(out) == {"constraints", "unsupported"}
    parse_constraints(out["constraints"], target_names=names)  # valid records, exact names
    for c in out["constraints"]:
        assert c["text"] in text or c["text"] == text.strip()
    for u in out["unsupported"]:
        assert isinstance(u["text"], str) and u["reason"]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text())
def test_arbitrary_unicode(text):
    _check(text)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(WORDS), max_size=40).map(" ".join))
def test_word_salad_from_the_grammar(text):
    _check(text)


@settings(max_examples=5, deadline=None)
@given(st.sampled_from(WORDS), st.integers(1, 3))
def test_huge_inputs(word, scale):
    text = " and ".join([f"stay {word} the vase"] * (400 * scale))
    _check(text[:MAX_INSTRUCTION_CHARS])
    _check("slow down " * (MAX_INSTRUCTION_CHARS // 5))  # over the limit: an InputError


@settings(max_examples=400, deadline=None)
@given(
    st.lists(st.lists(st.sampled_from(MIXED), min_size=1, max_size=12).map(" ".join), min_size=1, max_size=4)
)
def test_every_mix_of_the_lexicon_ends_in_constraints_unsupported_or_a_gelato_error(sentences):
    """The issue #11 property: random mixes of the lexicon's words (whole-path words, units, time words,
    several sentences, object names made of path words) never raise anything but a GelatoError."""
    _check(". ".join(sentences), [*NAMES, *PATH_NAMES])
