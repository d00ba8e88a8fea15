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
WORDS = sorted({" ".join(p) for p in phrase_table()} | {"the", "and", "10", "cm", "%", ",", ".", *NAMES})


def _check(text: str) -> None:
    try:
        out = parse_instruction(text, NAMES)
    except GelatoError:
        return
    assert set(out) == {"constraints", "unsupported"}
    parse_constraints(out["constraints"], target_names=NAMES)  # valid records, exact names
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
