"""The shipped object vocabulary."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.datasets.vocabulary import ObjectVocabulary, object_vocabulary
from gelato.errors import ValidationError


def test_shipped_list_is_large_and_has_imagenet_style_synonyms():
    vocab = object_vocabulary()
    assert len(vocab.classes) >= 300
    names = {n for c in vocab.classes for n in c}
    for name in ("Paralithodes camtschatica", "orang", "Eskimo dog"):
        assert name in names
    assert all(n == n.strip() and n for n in names)


def test_sampled_names_are_distinct_and_from_the_list():
    vocab = object_vocabulary()
    names = {n for c in vocab.classes for n in c}
    rng = np.random.default_rng(0)
    for _ in range(200):
        drawn = vocab.sample_names(rng, 6)
        assert len(set(drawn)) == 6 and set(drawn) <= names


def test_parsing_and_limits():
    vocab = ObjectVocabulary.from_text("# comment\n\na, b\nc\nd\ne\nf\ng, h\n")
    assert vocab.classes[0] == ("a", "b") and len(vocab.classes) == 6
    with pytest.raises(ValidationError):
        vocab.sample_names(np.random.default_rng(0), 7)
    with pytest.raises(ValidationError):
        ObjectVocabulary.from_text("a\nb")
