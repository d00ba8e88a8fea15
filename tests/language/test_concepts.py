"""The second reading (gelato.language.concepts, gelato.language.discourse_concepts): a clause the grammar
could not place is read as concepts, and gives a record only when exactly one signature fits and every
word is accounted for. For each signature: paraphrases beyond the sets' wording, and near misses — the
same concepts with one word too many — that must stay unsupported (a wrong record reported complete is
worse than "unsupported")."""

from __future__ import annotations

import pytest

from gelato.errors import ConstraintError
from gelato.language import parse_instruction
from gelato.language.concepts import SIGNATURES, Signature

from .edit_records import records as _records


def test_a_signature_needs_one_concept_of_each_need_and_allows_nothing_else():
    smooth = Signature("smooth_corners", (frozenset(["CORNER"]), frozenset(["SMOOTH"])), frozenset(["ANGLE"]))
    assert smooth.fits({"CORNER", "SMOOTH", "FUNCTION"})
    assert smooth.fits({"CORNER", "SMOOTH", "ANGLE", "PATH"})
    assert not smooth.fits({"CORNER", "ANGLE"})  # nothing smooths
    assert not smooth.fits({"CORNER", "SMOOTH", "NEG"})  # "don't round the corners"


def test_no_two_signatures_fit_the_same_needs():
    for a in SIGNATURES:
        needs = {next(iter(n)) for n in a.needs}
        assert [s.record for s in SIGNATURES if s.fits(needs)] == [a.record]


_SMOOTH = [{"type": "smooth_corners"}]


@pytest.mark.parametrize(
    ("scene", "text", "records"),
    [# corners made round with another verb or noun
     ("kitchen", "give every bend a gentle radius", _SMOOTH),
     ("kitchen", "turn each kink into a soft arc", _SMOOTH),
     ("kitchen", "ease all the corners into curves", _SMOOTH),
     ("desk", "put fillets on the corners", _SMOOTH),
     ("desk", "apply a radius to every corner sharper than 50 degrees",
      [{"type": "smooth_corners", "angle_deg": 50.0}]),
     ("desk", "the corners should get a small radius", _SMOOTH),
     # a topic, then a clause that refers back to it
     ("desk", "corners over 40 degrees: round them", [{"type": "smooth_corners", "angle_deg": 40.0}]),
     ("desk", "Sharp bends? Ease them.", _SMOOTH),
     # a pattern put on the path
     ("kitchen", "overlay a small zigzag on the trajectory", [{"type": "pattern", "kind": "zigzag"}]),
     ("kitchen", "put a zigzag with three periods on the path",
      [{"type": "pattern", "kind": "zigzag", "periods": 3.0}]),
     ("kitchen", "apply a slight wobble of the sine kind", None),  # "kind": no word of a pattern
     # a quadrant said with the plane or a verb of happening
     ("kitchen", "everything should happen in the fourth quadrant",
      [{"type": "bound", "axis": "x", "min": 0.0}, {"type": "bound", "axis": "y", "max": 0.0}]),
     ("kitchen", "the motion has to stay in the first quadrant of the xy plane",
      [{"type": "bound", "axis": "x", "min": 0.0}, {"type": "bound", "axis": "y", "min": 0.0}]),
     # the path made longer
     ("kitchen", "prolong the path by 10 cm", [{"type": "extend", "amount": 0.1}]),
     ("kitchen", "make the path 15 cm longer", [{"type": "extend", "amount": 0.15}]),
     ("kitchen", "elongate the trajectory 8 cm to the right", [{"type": "extend", "direction": "right",
                                                                "amount": 0.08}]),
     ("living_room", "lengthen the trajectory so it runs 20 cm past where it ends now",
      [{"type": "extend", "amount": 0.2}]),
     # the space over an object refused once
     ("kitchen", "the kettle must never be flown over", [{"type": "not_over", "target": "kettle"}])],
)  # fmt: skip
def test_paraphrases_read_as_concepts(scenes, scene, text, records):
    out = parse_instruction(text, scenes[scene])
    if records is None:
        assert out["constraints"] == [] and out["unsupported"]
        return
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    "text",
    [# smooth_corners: negated, kept, made sharper, limited to an object, a speed word
     "don't round the corners", "never smooth the corners", "keep the corners sharp",
     "make the corners sharper", "give the corners a radius near the vase", "Sharp bends? Keep them.",
     "smooth the path, keep the corners",
     # pattern: an object, an unsupported shape, a wobble of no kind
     "put a zigzag near the vase", "add a spiral to the path", "put a wobble on the path",
     "add a gentle curve near the vase",
     # quadrant: kept out of, avoided, entered never
     "all motion must stay out of the third quadrant", "avoid the second quadrant",
     "never enter the fourth quadrant",
     # extend: shorter, to an object, before the start, for a time, a pause
     "shorten the path by 10 cm", "make the path 10 cm shorter", "extend the path to the mug",
     "lengthen the path towards the kettle", "lengthen the path before the start",
     "make the path 10 cm longer at the start", "lengthen the path for 3 seconds",
     "lengthen the pause at the kettle",
     # not_over: two refusals cancel
     "no need to avoid flying over the vase"],
)  # fmt: skip
def test_near_misses_stay_unsupported(scenes, text):
    out = parse_instruction(text, scenes["kitchen"])
    assert out["constraints"] == [], text
    assert out["unsupported"], text


def test_a_record_read_as_concepts_takes_its_place_in_the_order(scenes):
    out = parse_instruction("go left, then give the corners a radius, then slow down", scenes["kitchen"])
    assert [c["type"] for c in out["constraints"]] == ["cartesian", "smooth_corners", "speed"]
    assert [c["order"] for c in out["constraints"]] == [0, 1, 2]
    assert out["constraints"][1]["text"] == "give the corners a radius"


def test_what_the_grammar_read_is_never_read_again(scenes):
    """A clause that gave a constraint keeps it; only its unsupported neighbour is read again."""
    out = parse_instruction("lift the whole path 3 cm and carry it on 5 cm past the goal", scenes["kitchen"])
    assert _records(out) == [{"type": "cartesian", "direction": "up", "amount": 0.03},
                             {"type": "extend", "amount": 0.05}]  # fmt: skip


def test_a_bad_value_of_the_one_record_that_fits_is_refused(scenes):
    with pytest.raises(ConstraintError, match="between 0 and 180"):
        parse_instruction("give the corners sharper than 400 degrees a radius", scenes["kitchen"])
