"""benchmarks/session.py times what it says: its large scene and one timed conversation."""

from __future__ import annotations

from gelato.scene import Scene
from gelato.session import Session
from tests.benchmark_modules import load_benchmark

from .session_scene import MARGIN_M, clearance


def test_the_large_case_has_every_primitive_and_a_safe_path() -> None:
    bench = load_benchmark("session")
    path, scene = bench.large_case(1000, 20)
    assert isinstance(scene, Scene) and len(scene) == 20 and len(set(scene.names)) == 20
    assert path.shape == (1000, 4)
    assert {o.primitive.shape for o in scene} == {"sphere", "cuboid", "cylinder", "cone", "capsule", "plane"}
    assert clearance(scene, path) >= MARGIN_M  # nothing inherited: every turn is judged on the margin
    named = {name for name in scene.names if any(name in words for words in bench.CONVERSATION)}
    assert named == {"red bowl", "blue bowl", "vase", "table"}  # the conversation's objects, all there


def test_one_conversation_is_timed_turn_by_turn_beside_its_baseline() -> None:
    bench = load_benchmark("session")
    session = Session.from_sample(bench.demo_sample())
    timings = bench.Timings()
    bench.play(session, timings)
    assert list(timings.turn) == list(bench.CONVERSATION) == list(timings.baseline)
    assert all(len(v) == 1 and v[0] > 0.0 for v in (*timings.turn.values(), *timings.baseline.values()))
    assert len(session.turns) == len(bench.CONVERSATION) and not timings.failed
    assert timings.all(timings.turn).shape == (len(bench.CONVERSATION),)
