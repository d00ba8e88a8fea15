"""Multi-turn corrections over one scene: ``Session.apply`` reshapes the current result, turn by turn.

How a turn is made (:meth:`Session.apply`):

1. The words become constraints (the same parser and options as :func:`gelato.reshape`); "more",
   "a bit more", "less", "too much" instead adjust the last turn (:mod:`gelato.session.adjust`).
2. What the earlier turns of the lineage achieved is carried into the solve as *holds*: absolute
   constraints at intensity 0 (a "closer to the bowl" turn that ended within 7.8 cm of it becomes
   "within 7.8 cm of the bowl"); see :func:`gelato.session.adjust.hold_from`.
3. The current path is reshaped for the new constraints plus the holds. When that cannot succeed
   because the new words contradict a hold ("farther from the bowl" after "closer to the bowl"), the
   newer words win: the contradicted holds (those a conflict names, else all) are dropped and the
   turn is solved again; the turn lists them in ``dropped``.
4. The result is judged against the path before it (the observer's constraint and sanity checks) and
   for safety against the scene, with the session's original as the reference for what the original
   path already broke; ``kept`` re-judges each earlier turn's own constraints against the path *that*
   turn started from, and ``undoes`` names the turns whose constraints held and fail now.

"less" backs off part of the last change: the path between the one before that turn and the one it
left (``1 - fraction`` of the way), judged with the turn's constraints at the lower intensity; when that
path fails a check it is solved again at that intensity instead. Its ``backs_off`` check measures that
the change got smaller.
"""

from __future__ import annotations

import logging
import os
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato._jsonio import read_json, write_json
from gelato.errors import GelatoError, InputError, SessionError
from gelato.sample import Sample, load_sample, sample_from_dict
from gelato.scene import Scene, load_scene, scene_to_dict
from gelato.session.adjust import adjustment, command, scaled
from gelato.session.export import out_dict
from gelato.session.solve import TurnSolver
from gelato.session.turn import Turn
from gelato.trajectory import Trajectory, validate_waypoints

__all__ = ["HELP", "Reply", "Session"]

logger = logging.getLogger(__name__)

HELP = (
    "type an instruction ('closer to the red bowl'), 'more' / 'a bit more' / 'less' / 'too much' to "
    "adjust the last one, 'undo', 'redo', 'reset', or 'quit'"
)


@dataclass(frozen=True)
class Reply:
    """What :meth:`Session.say` did with a line of text.

    Attributes:
        kind: ``"turn"``, ``"undo"``, ``"redo"``, ``"reset"``, ``"help"``, ``"quit"``, ``"empty"`` or
            ``"error"``.
        turn: the new turn (for ``"turn"``), else the turn now shown (None for the original).
        message: one line for the user.
        error: the text could not be done (the session is unchanged).
    """

    kind: str
    turn: Turn | None
    message: str
    error: bool = False


class Session:
    """A conversation about one path in one scene: apply, adjust, undo, redo, save.

    Args:
        trajectory: ``(N, 4)`` the path ``[x, y, z, v]`` to start from (scene frame, metres, m/s).
        scene: a :class:`~gelato.scene.Scene` or the path of a scene/sample file.
        sample: the sample's JSON (kept in ``SESSION.json``); built from the scene and the trajectory
            when None.
        agents, rounds, engine, observer, certified: as :func:`gelato.reshape`.
        robot, orientations_xyzw: as :func:`gelato.reshape`: every turn is judged on the arm too.
        robot_entry: the sample's ``robot`` entry, which places a ``robot`` given by name.
        original_joints: with ``robot``: the demonstrated joints of a path recorded in joint space
            (the sample's :attr:`~gelato.sample.Sample.original_joints`, one configuration per
            waypoint of ``trajectory``). Every turn is then judged on the arm planned from them, as
            ``gelato robot`` plans an OUT.json carrying them: the turn's start and its result alike,
            whichever turn it follows. Every path of a session has the original's N waypoints and its
            waypoint ``i`` is the demonstration's waypoint ``i`` moved by the turns so far, so the
            demonstrated posture is the right start at every turn (the arm keeps it where no turn
            moved the path, and a later turn's plan agrees with the earlier turn's where that turn
            left the path alone); seeding from the previous turn's plan instead would judge the
            same path differently depending on the turn it came from. They are kept in the session's
            sample (``original_joints``), so a saved session judges its turns the same way again.
        **language_options: the parser's options (``backend="llm"``, ``llm_config``, ``fallback``).

    The session is safe to drive from several threads (the web viewer does): turns run one at a time.
    """

    def __init__(
        self,
        trajectory: Trajectory | ArrayLike,
        scene: Scene | str | os.PathLike[str],
        *,
        sample: Mapping[str, Any] | None = None,
        agents: Sequence[str] | None = None,
        rounds: int = 3,
        engine: Any = None,
        observer: Any = None,
        certified: Any = None,
        robot: Any = None,
        orientations_xyzw: ArrayLike | None = None,
        robot_entry: Mapping[str, Any] | None = None,
        original_joints: Any = None,
        **language_options: Any,
    ) -> None:
        from gelato.agents import ObserverConfig, RefinementConfig
        from gelato.agents.orchestrator import resolve_agents

        resolve_agents(agents)  # unknown names and bad counts fail here, not at the first turn
        RefinementConfig(max_rounds=rounds)

        self.scene = scene if isinstance(scene, Scene) else load_scene(scene)
        raw = trajectory.waypoints if isinstance(trajectory, Trajectory) else trajectory
        self._original = validate_waypoints(raw, "the session's trajectory").copy()
        self._original.flags.writeable = False
        data = dict(sample) if sample is not None else scene_to_dict(self.scene)
        data["trajectory"] = self._original.tolist()
        if original_joints is not None and hasattr(original_joints, "to_dict"):
            if len(original_joints) != len(self._original):
                raise InputError(
                    f"original_joints has {len(original_joints)} points for {len(self._original)} "
                    "waypoints; give one point per waypoint"
                )
            data.setdefault("original_joints", original_joints.to_dict())  # a saved session keeps them
            if orientations_xyzw is not None:  # and the orientations they were demonstrated with (a
                # path from joints is no longer in the sample's trajectory to give them again)
                data.setdefault("orientations_xyzw", np.asarray(orientations_xyzw, dtype=float).tolist())
        self._sample = data
        self._observer = observer or ObserverConfig()
        if robot is not None:  # every turn is judged on the arm too (gelato.api.with_robot)
            from gelato.api import with_robot

            self._observer = with_robot(
                self._observer,
                robot,
                orientations_xyzw,
                robot_entry,
                scene=self.scene,
                original_joints=original_joints,
            )
        options = {"agents": agents, "rounds": rounds, "engine": engine, "certified": certified}
        self._solver = TurnSolver(
            self.scene, self._observer, self._original, {**options, "observer": self._observer}
        )
        self._language = dict(language_options)
        self._turns: list[Turn] = []
        self._results: dict[int, Any] = {}
        self._current = -1
        self._redo: list[int] = []
        self._lock = threading.RLock()

    @classmethod
    def from_sample(
        cls, sample: Sample | Mapping[str, Any] | str | os.PathLike[str], **options: Any
    ) -> Session:
        """A session on a sample (a :class:`~gelato.sample.Sample`, its JSON, or its file)."""
        if isinstance(sample, (str, os.PathLike)):
            sample = load_sample(sample)
        elif isinstance(sample, Mapping):
            sample = sample_from_dict(sample)
        if options.get("robot") is not None:
            options = {
                "orientations_xyzw": sample.orientations_xyzw,
                "robot_entry": sample.robot,
                "original_joints": sample.original_joints,
                **options,
            }
        return cls(sample.trajectory, sample.scene, sample=sample.raw, **options)

    # -- state --------------------------------------------------------------------------------------
    @property
    def original(self) -> NDArray[np.float64]:
        """``(N, 4)`` the path the session started from (read-only)."""
        return self._original

    @property
    def turns(self) -> tuple[Turn, ...]:
        """Every turn made, undone ones included (a tree: each turn names its ``parent``)."""
        return tuple(self._turns)

    history = turns

    @property
    def current(self) -> int:
        """Index of the turn shown; -1 = the original."""
        return self._current

    @property
    def current_turn(self) -> Turn | None:
        return self._turns[self._current] if self._current >= 0 else None

    @property
    def trajectory(self) -> NDArray[np.float64]:
        """``(N, 4)`` the path shown (read-only)."""
        return self._path(self._current)

    @property
    def lineage(self) -> list[int]:
        """The turns from the first to the shown one (each the parent of the next)."""
        return self._chain(self._current)

    @property
    def can_undo(self) -> bool:
        return self._current >= 0

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    @property
    def sample(self) -> dict[str, Any]:
        """The sample's JSON, its ``trajectory`` the session's original."""
        return dict(self._sample)

    def _path(self, index: int) -> NDArray[np.float64]:
        return self._original if index < 0 else self._turns[index].trajectory

    def _chain(self, index: int) -> list[int]:
        chain: list[int] = []
        while index >= 0:
            chain.append(index)
            index = self._turns[index].parent
        return chain[::-1]

    def _holding(self, index: int) -> list[Turn]:
        """The successful turns up to ``index`` whose effect still stands: a "less" replaces its turn,
        and a turn whose hold a later turn of the lineage dropped (the newer words won) is not carried
        again — its hold no longer holds on the path, so it would fail every later solve."""
        chain = [self._turns[i] for i in self._chain(index)]
        replaced = {t.replaces for t in chain if t.replaces is not None}
        dropped = {d for t in chain for d in t.dropped}
        return [t for t in chain if t.success and t.index not in replaced and t.index not in dropped]

    # -- navigation ---------------------------------------------------------------------------------
    def undo(self) -> int:
        """Show the turn before the shown one; returns the new :attr:`current`."""
        with self._lock:
            if self._current < 0:
                raise SessionError("nothing to undo: the original path is shown")
            self._redo.append(self._current)
            self._current = self._turns[self._current].parent
            return self._current

    def redo(self) -> int:
        """Show again the turn the last undo (or reset) left; returns the new :attr:`current`."""
        with self._lock:
            if not self._redo:
                raise SessionError("nothing to redo")
            self._current = self._redo.pop()
            return self._current

    def reset(self) -> int:
        """Show the original path (redo replays the turns one by one); returns -1."""
        with self._lock:
            self._redo.extend(reversed(self._chain(self._current)))
            self._current = -1
            return -1

    def show(self, index: int) -> int:
        """Show turn ``index`` (-1: the original), as a click on it in the history does."""
        with self._lock:
            if not -1 <= index < len(self._turns):
                raise SessionError(f"no turn {index}; turns: -1 (the original) to {len(self._turns) - 1}")
            if index != self._current:
                self._redo.clear()
            self._current = index
            return index

    # -- turns --------------------------------------------------------------------------------------
    def apply(self, instruction: str | Sequence[str] | Sequence[Mapping[str, Any]]) -> Turn:
        """Reshape the shown path by ``instruction`` (text, texts, or constraint dicts); a new turn.

        "more", "a bit more", "less", "too much" (the whole text) adjust the last turn instead.

        Raises:
            SessionError: nothing in the instruction can be done (every part unsupported).
            GelatoError: unknown or ambiguous object, malformed constraint, LLM failure. The session
                is unchanged.
        """
        if isinstance(instruction, str):
            adjust = adjustment(instruction)
            if adjust is not None:
                kind, fraction = adjust
                return (
                    self.more(fraction, words=instruction)
                    if kind == "more"
                    else self.less(fraction, words=instruction)
                )
            if not instruction.strip():
                raise SessionError("the instruction is empty")
            name = command(instruction)
            if name is not None:
                raise SessionError(
                    f"{instruction!r} is a session command: call {name}() or say({instruction!r})"
                )
        from gelato.api import parse_any
        from gelato.constraints import parse_constraints

        with self._lock:
            started = time.perf_counter()  # the turn's time includes parsing (an LLM's answer too)
            parsed = parse_any(instruction, self.scene, self._language)
            records = parse_constraints(parsed["constraints"], self.scene.names)
            unsupported = tuple(dict(u) for u in parsed.get("unsupported", []))
            if not records:
                reason = unsupported[0].get("reason", "") if unsupported else ""
                raise SessionError(
                    f"nothing in {_words(instruction)!r} can be done" + (f": {reason}" if reason else "")
                )
            own = [r.model_dump(mode="json", exclude_none=True) for r in records]
            return self._make_turn(
                _words(instruction), "instruction", own, unsupported, base=self._current, started=started
            )

    def more(self, fraction: float = 1.0, *, words: str | None = None) -> Turn:
        """Repeat the last instruction on the shown path, at ``fraction`` of its intensity."""
        with self._lock:
            source = self._source()
            shown = self.current_turn
            last: tuple[dict[str, Any], ...] = ()
            if shown is not None and shown.source == source.index:  # "more" after "more": compound
                last = shown.own_constraints
            if len(last) != len(source.own_constraints):
                last = source.own_constraints
            k_abs = 1.0 + 0.5 * fraction
            own = [
                s
                for c, prev in zip(source.own_constraints, last, strict=True)
                if (s := scaled(c, fraction, k_abs, absolute_from=prev))
            ]
            if not own:
                raise SessionError(
                    f"'more' has nothing to increase in turn {source.index} ({source.instruction!r})"
                )
            return self._make_turn(words or "more", "more", own, (), base=self._current, source=source.index)

    def less(self, fraction: float = 0.5, *, words: str | None = None) -> Turn:
        """Back off ``fraction`` of the shown turn's change (see the module)."""
        if not 0.0 < fraction < 1.0:
            raise SessionError(
                f"'less' backs off a fraction between 0 and 1 of the last change, got {fraction!r}"
            )
        with self._lock:
            last = self.current_turn
            if last is None:
                raise SessionError("nothing to back off: the original path is shown")
            keep = 1.0 - fraction
            own = [s for c in last.own_constraints if (s := scaled(c, keep, 1.0 - 0.5 * fraction))]
            if not own:
                raise SessionError(
                    f"'less' has nothing to reduce in turn {last.index} ({last.instruction!r})"
                )
            return self._make_turn(
                words or "less",
                "less",
                own,
                (),
                base=last.base,
                source=self._source().index,
                replaces=last.index,
                blend=keep,
            )

    def _source(self) -> Turn:
        turn = self.current_turn
        if turn is None:
            raise SessionError("nothing to repeat: no instruction has been applied yet")
        while turn.source is not None:
            turn = self._turns[turn.source]
        return turn

    def _make_turn(
        self,
        instruction: str,
        kind: str,
        own: list[dict[str, Any]],
        unsupported: tuple[dict[str, Any], ...],
        *,
        base: int,
        source: int | None = None,
        replaces: int | None = None,
        blend: float | None = None,
        started: float | None = None,
    ) -> Turn:
        t0 = time.perf_counter() if started is None else started
        earlier = [(t, self._path(t.base)) for t in self._holding(base)]
        too_far = None if replaces is None else self._path(replaces)
        # a "less" backs off turn ``replaces`` (its parent): the holds that turn dropped stay dropped
        left_out = () if replaces is None else self._turns[replaces].dropped
        result, fields = self._solver.judge(
            self._path(base), own, earlier, too_far, blend, replaces, left_out=left_out
        )
        turn = Turn(
            index=len(self._turns),
            instruction=instruction,
            kind=kind,
            parent=self._current,
            base=base,
            unsupported=unsupported,
            source=source,
            replaces=replaces,
            elapsed_s=time.perf_counter() - t0,
            **fields,
        )
        self._turns.append(turn)
        self._results[turn.index] = result
        self._current = turn.index
        self._redo.clear()
        logger.info("%s (%.0f ms)", turn.summary, 1e3 * turn.elapsed_s)
        return turn

    # -- words --------------------------------------------------------------------------------------
    def say(self, text: str) -> Reply:
        """Do what a line of text says: a command, an adjustment or an instruction. Never raises
        :class:`~gelato.errors.GelatoError`: a line that cannot be done is an error :class:`Reply`."""
        if not text.strip():
            return Reply("empty", self.current_turn, HELP)
        name = command(text)
        if name in ("quit", "help"):
            return Reply(name, self.current_turn, "bye" if name == "quit" else HELP)
        try:
            if name is not None:
                getattr(self, name)()
                return Reply(name, self.current_turn, self.describe_shown())
            turn = self.apply(text)
            return Reply("turn", turn, turn.summary)
        except GelatoError as exc:
            return Reply("error", self.current_turn, str(exc), error=True)

    def describe_shown(self) -> str:
        """One line: which path is shown."""
        turn = self.current_turn
        return "showing the original path" if turn is None else f"showing {turn.summary}"

    # -- files --------------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """``SESSION.json``: ``{"sample", "turns", "current"}`` (contract) plus ``redo`` and ``version``."""
        with self._lock:
            return {
                "version": 1,
                "sample": dict(self._sample),
                "turns": [t.to_dict() for t in self._turns],
                "current": self._current,
                "redo": list(self._redo),
            }

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write ``SESSION.json`` atomically."""
        write_json(path, self.to_dict())

    @classmethod
    def load(cls, path: str | os.PathLike[str], **options: Any) -> Session:
        """A session from ``SESSION.json`` (options as the constructor's); ``InputError`` when malformed."""
        return cls.from_dict(read_json(path), source=str(path), **options)

    @classmethod
    def from_dict(cls, data: Any, source: str = "session", **options: Any) -> Session:
        if not isinstance(data, Mapping) or not isinstance(data.get("sample"), Mapping):
            raise InputError(
                f"{source}: a session must be a JSON object with 'sample', 'turns' and 'current'"
            )
        session = cls.from_sample(sample_from_dict(data["sample"], f"{source}'s sample"), **options)
        raw_turns = data.get("turns", [])
        if not isinstance(raw_turns, list):
            raise InputError(f"{source}: 'turns' must be a list")
        n = len(session._original)
        session._turns = [Turn.from_dict(t, i, n, source) for i, t in enumerate(raw_turns)]
        current = data.get("current", len(raw_turns) - 1)
        if not isinstance(current, int) or isinstance(current, bool) or not -1 <= current < len(raw_turns):
            raise InputError(
                f"{source}: 'current' must be -1 or a turn index below {len(raw_turns)}, got {current!r}"
            )
        redo = data.get("redo", [])
        if not isinstance(redo, list) or not all(
            isinstance(i, int) and 0 <= i < len(raw_turns) for i in redo
        ):
            raise InputError(f"{source}: 'redo' must be a list of turn indices")
        session._current, session._redo = current, list(redo)
        return session

    def to_out_dict(self) -> dict[str, Any]:
        """The shown result as ``OUT.json`` (what the viewer's Export writes), plus a ``session`` entry
        (:func:`gelato.session.export.out_dict`)."""
        with self._lock:
            turn = self.current_turn
            lineage = self.lineage
            return out_dict(
                turn,
                None if turn is None else self._results.get(turn.index),
                self._original if turn is None else self._path(turn.base),
                self._original,
                self.scene,
                self._observer,
                {
                    "turn": self._current,
                    "lineage": lineage,
                    "instructions": [self._turns[i].instruction for i in lineage],
                },
            )


def _words(instruction: Any) -> str:
    if isinstance(instruction, str):
        return instruction.strip()
    items = list(instruction)
    if all(isinstance(i, str) for i in items):
        return "; ".join(items)
    from gelato.constraints import parse_constraints

    try:
        return "; ".join(r.describe() for r in parse_constraints(items))
    except GelatoError:
        return f"{len(items)} constraint(s)"
