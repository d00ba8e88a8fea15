"""Dataset folders: writing ``manifest.json`` + ``samples.jsonl``, and reading them (or OVITA folders) back.

A dataset folder (``shared/contracts.md``) holds ``manifest.json`` (kind, seed, n, options, counts per
split) and ``samples.jsonl`` (one sample a line). ``samples.jsonl`` is written first and the manifest
last, each atomically, so a folder with samples but no manifest is an interrupted run and is refused.

:func:`load_dataset` also accepts a folder of OVITA-format JSON files (``{"trajectory", "objects":
[{"name", "x", "y", "z"}], "instruction", "constraints"}``), one sample a file: each becomes a test
sample with its file name as ``id`` and no expected constraints (OVITA's ``constraints`` is free text,
kept as it is).
"""

from __future__ import annotations

import json
import logging
import os
import tempfile
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any, NamedTuple

from gelato._jsonio import read_json, write_json
from gelato.errors import InputError

__all__ = [
    "MANIFEST_NAME",
    "SAMPLES_NAME",
    "LoadedDataset",
    "Samples",
    "encode_sample",
    "load_dataset",
    "prepare_output_dir",
    "write_lines",
    "write_manifest",
    "write_samples",
]

log = logging.getLogger(__name__)

MANIFEST_NAME = "manifest.json"
SAMPLES_NAME = "samples.jsonl"
_OVITA_KEYS = ("trajectory", "objects", "instruction")


# -- writing ----------------------------------------------------------------------------------------
def prepare_output_dir(out_dir: str | os.PathLike[str], *, force: bool = False) -> Path:
    """Create ``out_dir`` (and parents) or check that it may be written.

    A folder that holds anything is refused unless ``force``; with ``force`` only ``manifest.json``
    and ``samples.jsonl`` are replaced and every other file is left alone. The old manifest is removed
    first, so an interrupted run never leaves a manifest that describes other samples.

    Raises:
        InputError: ``out_dir`` is a file, or a non-empty folder without ``force``.
    """
    path = Path(out_dir)
    if path.exists() and not path.is_dir():
        raise InputError(f"{path} is a file, not a folder; give --out a folder for the dataset")
    if path.is_dir() and any(path.iterdir()):
        if not force:
            raise InputError(
                f"{path} is not empty; choose an empty or new folder, or pass --force to replace its "
                f"{MANIFEST_NAME} and {SAMPLES_NAME} (other files are kept)"
            )
        (path / MANIFEST_NAME).unlink(missing_ok=True)
    path.mkdir(parents=True, exist_ok=True)
    return path


def encode_sample(sample: Mapping[str, Any]) -> str:
    """One compact JSON line (no NaN, keys in the order given): the same sample gives the same bytes."""
    return json.dumps(sample, separators=(",", ":"), allow_nan=False)


def write_samples(out_dir: Path, samples: Iterable[Mapping[str, Any]]) -> int:
    """Write ``samples.jsonl`` from sample dicts; return the number of lines."""
    return write_lines(out_dir, (encode_sample(s) for s in samples))


def write_lines(out_dir: Path, lines: Iterable[str]) -> int:
    """Write ``samples.jsonl`` atomically (temporary file + rename) from encoded lines; return the count."""
    fd, tmp = tempfile.mkstemp(prefix=f".{SAMPLES_NAME}.", dir=out_dir)
    count = 0
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            for line in lines:
                fh.write(line)
                fh.write("\n")
                count += 1
        os.replace(tmp, out_dir / SAMPLES_NAME)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _readable(out_dir / SAMPLES_NAME)
    return count


def write_manifest(out_dir: Path, manifest: Mapping[str, Any]) -> None:
    write_json(out_dir / MANIFEST_NAME, dict(manifest))
    _readable(out_dir / MANIFEST_NAME)


def _readable(path: Path) -> None:
    """Give a file written through a private temporary file the usual permissions (0o666 minus umask)."""
    umask = os.umask(0)
    os.umask(umask)
    path.chmod(0o666 & ~umask)


# -- reading ----------------------------------------------------------------------------------------
class Samples:
    """The samples of a dataset folder, read lazily; iterate as often as needed.

    Each item is one sample dict (the ``samples.jsonl`` line, or an OVITA file with ``id``, ``split``
    and ``expected`` added).
    """

    def __init__(
        self,
        root: Path,
        files: tuple[Path, ...] | None,
        split: str | None = None,
        counts: Mapping[str, int] | None = None,
    ) -> None:
        self._root = root
        self._files = files  # None: samples.jsonl; else OVITA files
        self._split = split
        self._counts = dict(counts) if counts else None  # from the manifest, for len()

    def split(self, name: str) -> Samples:
        """Only the samples of split ``name`` (``train``, ``val`` or ``test``)."""
        if name not in ("train", "val", "test"):
            raise InputError(f"unknown split {name!r}; splits: train, val, test")
        return Samples(self._root, self._files, name, self._counts)

    def __iter__(self) -> Iterator[dict[str, Any]]:
        source = self._jsonl() if self._files is None else self._ovita()
        for sample in source:
            if self._split is None or sample.get("split") == self._split:
                yield sample

    def __len__(self) -> int:
        if self._counts is not None:
            return sum(self._counts.values()) if self._split is None else self._counts.get(self._split, 0)
        return sum(1 for _ in self)

    def _jsonl(self) -> Iterator[dict[str, Any]]:
        path = self._root / SAMPLES_NAME
        with path.open(encoding="utf-8") as fh:
            for line_no, line in enumerate(fh, start=1):
                if not line.strip():
                    continue
                try:
                    sample = json.loads(line)
                except json.JSONDecodeError as exc:
                    raise InputError(f"{path}: line {line_no} is not valid JSON ({exc.msg})") from None
                if not isinstance(sample, dict):
                    raise InputError(f"{path}: line {line_no} is not a JSON object")
                yield sample

    def _ovita(self) -> Iterator[dict[str, Any]]:
        for path in self._files or ():
            yield ovita_sample(path)


class LoadedDataset(NamedTuple):
    """``manifest, samples = load_dataset(DIR)``."""

    manifest: dict[str, Any]
    samples: Samples


def ovita_sample(path: Path) -> dict[str, Any]:
    """One OVITA-format JSON file as a gelato sample (``id`` = file stem, split ``test``)."""
    data = read_json(path)
    if not isinstance(data, dict):
        raise InputError(f"{path}: an OVITA sample must be a JSON object")
    missing = [k for k in _OVITA_KEYS if k not in data]
    if missing:
        raise InputError(
            f"{path}: an OVITA sample needs {', '.join(_OVITA_KEYS)}; missing {', '.join(missing)}"
        )
    sample: dict[str, Any] = {"id": path.stem, "split": "test"}
    sample.update(data)
    sample.setdefault("expected", {"constraints": []})
    return sample


def load_dataset(path: str | os.PathLike[str]) -> LoadedDataset:
    """Open a dataset folder written by ``gelato dataset generate``, or a folder of OVITA JSON samples.

    Args:
        path: the folder (``manifest.json`` or ``samples.jsonl`` inside it are accepted too).

    Returns:
        ``(manifest, samples)``; for an OVITA folder the manifest is made up: ``{"kind": "ovita", "n",
        "counts": {"test": n}, "speed_shift": None}`` (OVITA's LaTTe conversions add +0.3 to speeds,
        which the files do not record).

    Raises:
        InputError: no such folder, an interrupted dataset (samples without manifest), a malformed
            manifest, or a folder with neither ``samples.jsonl`` nor ``*.json`` samples.
    """
    root = Path(path)
    if root.is_file() and root.name in (MANIFEST_NAME, SAMPLES_NAME):
        root = root.parent
    if not root.is_dir():
        raise InputError(f"{root}: no such dataset folder")
    if (root / SAMPLES_NAME).is_file():
        if not (root / MANIFEST_NAME).is_file():
            raise InputError(
                f"{root} has {SAMPLES_NAME} but no {MANIFEST_NAME}: the generation was interrupted; "
                "generate it again"
            )
        manifest = read_json(root / MANIFEST_NAME)
        if not isinstance(manifest, dict) or "kind" not in manifest:
            raise InputError(f"{root / MANIFEST_NAME}: not a dataset manifest (no 'kind')")
        counts = manifest.get("counts")
        known = isinstance(counts, dict) and all(isinstance(v, int) for v in counts.values())
        return LoadedDataset(manifest, Samples(root, None, counts=counts if known else None))
    files = tuple(sorted(p for p in root.glob("*.json") if p.name != MANIFEST_NAME))
    if not files:
        raise InputError(
            f"{root} holds neither {SAMPLES_NAME} nor OVITA-format *.json samples; "
            "generate one with 'gelato dataset generate'"
        )
    log.info("reading %d OVITA-format samples from %s", len(files), root)
    manifest = {
        "kind": "ovita",
        "n": len(files),
        "counts": {"test": len(files)},
        "speed_shift": None,
        "source": str(root),
    }
    return LoadedDataset(manifest, Samples(root, files))
