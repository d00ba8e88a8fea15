"""Tokens keep offsets into the original text; clauses split at punctuation and connectives."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from gelato.language.tokens import split_clauses, tokenize


@given(st.text())
def test_offsets_point_into_the_original_text(text):
    for t in tokenize(text):
        assert 0 <= t.start < t.end <= len(text)
        assert t.text  # never empty


def test_normalisation():
    words = [t.text for t in tokenize("Don’t hit the ＶASE, 10cm!")]
    assert words == ["don't", "hit", "the", "vase", ",", "10", "cm", "!"]


def test_split_at_connectives_and_keep_protected_ranges():
    tokens = tokenize("avoid the black and gold spider, and then go left; slow down")
    segments = split_clauses(tokens, protected=[(2, 4)])
    texts = [" ".join(t.text for t in s.tokens) for s in segments]
    assert texts == ["avoid the black and gold spider", "go left", "slow down"]
    assert [s.connective for s in segments] == ["", "and then", ""]
