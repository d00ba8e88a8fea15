"""Ahead-of-time twins of the kernels a reshape runs, so that a warm process never starts numba.

numba's JIT cache still costs a process about 1.2 s before the first kernel runs (importing numba,
then building its compiler context to load even one cached kernel). The kernels a reshape calls from
Python — :data:`SIGNATURES` — are therefore also compiled once, ahead of time, by ``numba.pycc`` into
a small extension module in the cache folder; loading it takes about a millisecond and needs no numba.

The twins are the same kernels: each exported function is a one-line trampoline calling the numba
dispatcher of the kernel, so numba compiles the kernel itself with its own options (``error_model``,
``inline``) exactly as the JIT does. The module is compiled for the generic CPU of the architecture
(no host-specific instructions); no kernel uses ``fastmath``, so every result is bitwise the JIT's
(``tests/test_startup.py`` checks it). A twin runs only when the arguments have exactly the types it
was compiled for (:func:`lookup`: dtypes, dimensions, C order, writable outputs, ``float`` / ``int`` /
``bool`` scalars); any other call goes to numba's dispatcher, as do the kernels without a twin (the
multi-core loops of large batches).

When the module is missing (the first run after an install or after a kernel changed):

* the process runs on numba's JIT, but first compiles the kernels of a reshape together with a
  builder process it starts in the background (``python -m gelato.geometry.kernel_cache --build``):
  each takes the next kernel nobody has taken, from opposite ends (per-kernel file locks), and loads
  the other's from numba's on-disk cache — two cores compile what one did;
* the builder then compiles the module from those same kernels, at low priority, and other processes
  find it from then on. A build that fails (no C compiler, no ``setuptools``, no Python headers)
  leaves ``<stem>.failed`` saying why, and gelato runs on the JIT alone until the kernels' source or
  the toolchain's versions change (or the file is deleted).

Folder: ``$NUMBA_CACHE_DIR/gelato`` when set, else this package's ``__pycache__`` when writable, else
``~/.cache/gelato``; the file names carry a hash of the kernels' source, numba's, llvmlite's and NumPy's
versions and the Python build, so a stale module is never loaded. The module is built from numba's
JIT cache, so it is exactly as fresh as that cache (``docs/engine.md``, Limitations: numba does not
notice an edit of a kernel in another file than the one that calls it). ``GELATO_AOT=0`` (or
``NUMBA_DISABLE_JIT=1``) turns all this off; ``python -m gelato.geometry.kernel_cache`` builds the
module now and says where it is.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.machinery
import importlib.util
import logging
import os
import sys
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

__all__ = ["SIGNATURES", "build", "cache_dir", "enabled", "jit_arguments", "lookup", "module_path", "status"]

logger = logging.getLogger(__name__)

#: export name -> (argument types, return type). Arrays: ``F``/``I``/``B`` (float64 / int64 / bool),
#: then the number of dimensions, C order; ``r`` an input typed read-only, ``w`` an output (must be
#: writable), no suffix an input typed writable (so that a callee it shares with another kernel is
#: compiled once: ``external_forces``' ``P`` is ``solve_loop``'s ``W`` in ``external_pass``). Scalars:
#: ``f8``, ``i8``, ``b1``. The kernels declare these names with ``njit(export=...)``.
SIGNATURES: dict[str, tuple[str, str]] = {
    "query_scene": ("I1r F2r F3r F2r F2r F3w F3w F2w", "none"),
    "points_distance": ("i8 F1r F2r F1r F2r F2w F2w F1w", "none"),
    "points_closest": ("i8 F1r F2r F1r F2r F2w F2w F1w", "none"),
    "points_all": ("i8 F1r F2r F1r F2r F2w F2w F1w", "none"),
    "clearance_scan": ("F2r F2r f8 f8 B1r", "(f8, i8, i8)"),
    "repair": ("F2w B1r B1r F2r f8 f8 i8", "(i8, b1)"),
    "solve_loop": ("F2r F2r F2r f8 f8 f8 f8 f8 f8 i8 f8 f8 b1 F2w F1w", "(i8, b1)"),
    "external_forces": ("F2 F2r F2r F2r f8 f8", "(F2, F1)"),
}

#: While the module is missing, a run compiles the JIT kernels of a reshape, biggest first, while the
#: builder compiles every kernel from the other end; each loads the kernels the other compiled from
#: numba's cache. The run takes ``solve_loop`` (its compile is most of the work) at once, since the
#: builder starts a second or two later; the halves then take about as long.
_RUN_ORDER = ("solve_loop", "external_forces", "clearance_scan", "points_distance", "query_scene")
_BUILDER_ORDER = (
    "query_scene",
    "points_distance",
    "clearance_scan",
    "repair",
    "points_closest",
    "points_all",
    "external_forces",
    "solve_loop",
)

#: the files the module is compiled from (relative to the ``gelato`` package) and their modules
_SOURCES = ("geometry/kernels.py", "engine/kernels.py", "engine/safety.py", "geometry/_jit.py")
_MODULES = ("gelato.geometry.kernels", "gelato.engine.kernels", "gelato.engine.safety")
_FALSE = ("0", "off", "no", "false")
_DTYPES = {"F": np.dtype(np.float64), "I": np.dtype(np.int64), "B": np.dtype(np.bool_)}

_LOCK = threading.Lock()
_table: dict[str, tuple[Callable[..., Any], tuple[Callable[[Any], bool], ...]]] | None = None
_codes: dict[str, tuple[str, ...]] = {}


# -- use -------------------------------------------------------------------------------------------
def enabled() -> bool:
    """Whether twins may be used here: a POSIX platform, not turned off, not inside the builder."""
    if os.environ.get("GELATO_AOT", "1").strip().lower() in _FALSE:
        return False
    if os.environ.get("NUMBA_DISABLE_JIT", "0").strip() not in ("", "0"):
        return False
    if os.environ.get("_GELATO_AOT_BUILDER"):
        return False
    return sys.platform.startswith(("linux", "darwin"))


def lookup(name: str, args: Sequence[Any]) -> Callable[..., Any] | None:
    """The twin of export ``name`` if it is available and accepts ``args`` exactly, else None."""
    table = _table if _table is not None else _load_table()
    entry = table.get(name)
    if entry is None:
        return None
    function, checks = entry
    if len(args) != len(checks):
        return None
    for value, check in zip(args, checks, strict=True):
        if not check(value):
            return None
    return function


def jit_arguments(name: str, args: tuple[Any, ...]) -> tuple[Any, ...]:
    """``args`` for numba's dispatcher of export ``name``, typed as the twin's signature types them.

    Inputs marked ``r`` become read-only views and unmarked inputs writable (a read-only one is
    copied): numba then compiles one specialisation per kernel, the one the build also compiles and
    caches, instead of one per combination of flags the callers happen to pass.
    """
    codes = _codes.get(name)
    if codes is None:
        codes = _codes[name] = tuple(SIGNATURES[name][0].split())
    converted = list(args)
    for i, value in enumerate(converted[: len(codes)]):
        if not isinstance(value, np.ndarray) or codes[i][0] not in _DTYPES:
            continue
        if codes[i].endswith("r") and value.flags.writeable:
            view = value.view()
            view.flags.writeable = False
            converted[i] = view
        elif not codes[i].endswith(("r", "w")) and not value.flags.writeable:
            converted[i] = value.copy()
    return tuple(converted)


def _check(code: str) -> Callable[[Any], bool]:
    if code == "f8":
        return lambda v: isinstance(v, float)  # float and np.float64; an int would be typed int64
    if code == "i8":
        return lambda v: type(v) is int or type(v) is np.int64
    if code == "b1":
        return lambda v: type(v) is bool or type(v) is np.bool_
    dtype, ndim, output = _DTYPES[code[0]], int(code[1]), code.endswith("w")

    def check(v: Any) -> bool:
        return (
            type(v) is np.ndarray
            and v.dtype == dtype
            and v.ndim == ndim
            and v.flags.c_contiguous
            and (not output or v.flags.writeable)
        )

    return check


def _load_table() -> dict[str, tuple[Callable[..., Any], tuple[Callable[[Any], bool], ...]]]:
    global _table
    with _LOCK:
        if _table is None:
            module = None
            if enabled():
                try:
                    module = _find_or_start()
                except Exception as exc:  # never let the cache break a run: numba's JIT is still there
                    logger.warning("ahead-of-time kernels unavailable (%s); using numba's JIT", exc)
            _table = _table_of(module)
        return _table


def _table_of(
    module: ModuleType | None,
) -> dict[str, tuple[Callable[..., Any], tuple[Callable[[Any], bool], ...]]]:
    if module is None:
        return {}
    return {
        name: (getattr(module, name), tuple(_check(code) for code in args.split()))
        for name, (args, _) in SIGNATURES.items()
        if hasattr(module, name)
    }


def _find_or_start() -> ModuleType | None:
    """The module if it is built; else start the builder and compile the JIT kernels along with it."""
    key = _key()
    path, failed = module_path(key), _failed_path(key)
    if path.exists():
        try:
            return _import(path)
        except (ImportError, OSError) as exc:  # damaged: remove it, so that a later run builds it again
            logger.warning("cannot load %s (%s); removed it, numba's JIT is used", path, exc)
            path.unlink(missing_ok=True)
            return None
    if failed.exists():
        reason = failed.read_text(errors="replace").strip().splitlines()[:1] or ["no reason recorded"]
        logger.info("ahead-of-time kernels unavailable (%s, %s); numba's JIT is used", failed, reason[0])
        return None
    cache_dir().mkdir(parents=True, exist_ok=True)
    with _FileLock(_lock_path(key, "build"), blocking=False) as lock:
        idle = lock.acquired  # nobody is building: start the builder (it takes the lock itself)
    if idle:
        _start_builder(wait=False)
    _compile_jit(key, list(_RUN_ORDER))
    return None


# -- where -----------------------------------------------------------------------------------------
def cache_dir() -> Path:
    """The folder of the extension module (see the module docstring)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"]) / "gelato"
    here = Path(__file__).resolve().parent / "__pycache__"
    if os.access(here if here.exists() else here.parent, os.W_OK):
        return here
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "gelato"


def _key() -> str:
    """Hash of everything the module depends on: the kernels' source and the toolchain's versions."""
    digest = hashlib.sha256()
    package = Path(__file__).resolve().parent.parent
    for relative in (*_SOURCES, "geometry/kernel_cache.py"):
        digest.update((package / relative).read_bytes())
    for name in ("numba", "llvmlite"):
        spec = importlib.util.find_spec(name)
        origin = Path(spec.origin) if spec is not None and spec.origin else None
        version = origin.parent / "_version.py" if origin is not None else None
        digest.update(version.read_bytes() if version is not None and version.exists() else b"-")
    import platform

    build = (np.__version__, sys.version, sys.implementation.cache_tag, sys.platform, platform.machine())
    digest.update(repr(build).encode())
    return digest.hexdigest()[:16]


def _stem(key: str) -> str:
    return f"_gelato_kernels_{key}"


def module_path(key: str | None = None) -> Path:
    """Path of the extension module of the current kernels (it may not exist yet)."""
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    return cache_dir() / f"{_stem(key or _key())}{suffix}"


def _failed_path(key: str) -> Path:
    return cache_dir() / f"{_stem(key)}.failed"


def _lock_path(key: str, what: str) -> Path:
    return cache_dir() / f"{_stem(key)}.{what}.lock"


def status() -> str:
    """One sentence: where the module is, or why it is not used."""
    if not enabled():
        return "ahead-of-time kernels are turned off here (GELATO_AOT, NUMBA_DISABLE_JIT or the platform)"
    key = _key()
    if module_path(key).exists():
        return f"ahead-of-time kernels: {module_path(key)}"
    if _failed_path(key).exists():
        return (
            f"ahead-of-time kernels failed to build (see {_failed_path(key)}; --force tries again); "
            "numba's JIT is used"
        )
    return f"ahead-of-time kernels not built yet (they will be in {cache_dir()})"


# -- build -----------------------------------------------------------------------------------------
def build(force: bool = False) -> ModuleType | None:
    """Build the module now if it is missing (or with ``force``), wait for it, load it and use it."""
    global _table
    key = _key()
    if force:
        module_path(key).unlink(missing_ok=True)
        _failed_path(key).unlink(missing_ok=True)
    if not module_path(key).exists() and not _failed_path(key).exists():
        cache_dir().mkdir(parents=True, exist_ok=True)
        _start_builder(wait=True)
    module = _import(module_path(key)) if module_path(key).exists() else None
    if module is not None and enabled():
        with _LOCK:
            _table = _table_of(module)
    return module


def _import(path: Path) -> ModuleType:
    name = path.name.split(".")[0]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot load {path}")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _start_builder(wait: bool) -> None:
    """Run ``python -m gelato.geometry.kernel_cache --build`` (in the background unless ``wait``)."""
    import subprocess

    package_root = str(Path(__file__).resolve().parent.parent.parent)
    env = dict(os.environ, _GELATO_AOT_BUILDER="1")
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH", "")) if p)
    command = [sys.executable, "-m", "gelato.geometry.kernel_cache", "--build"]
    if wait:
        subprocess.run(command, env=env, stdin=subprocess.DEVNULL, capture_output=True, check=False)
        return
    logger.info("compiling gelato's kernels (once): numba's JIT now, the ahead-of-time module after")
    # started by a launcher that exits at once: the builder is nobody's child (it outlives this process
    # if it must, and is no process of this one's that a caller waits for or counts)
    launcher = (
        "import subprocess, sys\n"
        "log = open(sys.argv[1], 'ab')\n"
        "subprocess.Popen(sys.argv[2:], stdin=subprocess.DEVNULL, stdout=log, stderr=log,"
        " start_new_session=True)\n"
    )
    subprocess.run(
        [sys.executable, "-c", launcher, str(cache_dir() / "build.log"), *command],
        env=env,
        stdin=subprocess.DEVNULL,
        capture_output=True,
        check=False,
        timeout=120,
    )


def _compile_jit(key: str, names: list[str]) -> dict[str, Any]:
    """Compile (or load from numba's cache) the JIT kernel of each export, sharing the work.

    Each export is taken under its own file lock; one that another process holds is deferred and
    taken after the free ones, by which time it is usually in numba's cache. Returns the dispatchers.
    """
    import importlib

    from gelato.geometry import _jit

    for module in _MODULES:  # a process that never imported the engine (gelato register) declares it now
        importlib.import_module(module)
    _jit.materialize()
    kernels = _jit.exported()
    deferred: list[str] = []
    for blocking, todo in ((False, names), (True, deferred)):
        for name in todo:
            with _FileLock(_lock_path(key, name), blocking=blocking) as lock:
                if not lock.acquired:
                    deferred.append(name)
                    continue
                started = time.perf_counter()
                kernels[name].dispatcher.compile(_argument_types(name))
                logger.debug("JIT kernel %s ready in %.1f s", name, time.perf_counter() - started)
    return {name: kernels[name].dispatcher for name in names}


def _builder() -> int:
    """The builder process: compile the JIT kernels (from the end of the list), then the module."""
    import warnings

    warnings.simplefilter("ignore")  # numba.pycc announces its pending deprecation
    key = _key()
    path, failed = module_path(key), _failed_path(key)
    with _FileLock(_lock_path(key, "build"), blocking=True):
        if path.exists() or failed.exists():
            return 0
        try:
            started = time.perf_counter()
            dispatchers = _compile_jit(key, list(_BUILDER_ORDER))
            logger.info("JIT kernels compiled or loaded in %.1f s", time.perf_counter() - started)
            with contextlib.suppress(OSError):  # the module is for later runs: leave the cores to them
                os.nice(10)
            _compile_module(dispatchers, path)
            logger.info("ahead-of-time module %s built in %.1f s", path.name, time.perf_counter() - started)
        except Exception as exc:
            failed.write_text(f"{type(exc).__name__}: {exc}\n")
            logger.warning("could not compile gelato's kernels ahead of time (%s); see %s", exc, failed)
            return 1
    for stale in cache_dir().glob("_gelato_kernels_*"):
        if not stale.name.startswith(_stem(key)):
            stale.unlink(missing_ok=True)
    return 0


def _argument_types(name: str) -> tuple[Any, ...]:
    return tuple(_numba_type(code) for code in SIGNATURES[name][0].split())


def _numba_type(code: str) -> Any:
    from numba import types

    scalars = {"f8": types.float64, "i8": types.int64, "b1": types.boolean, "none": types.none}
    if code in scalars:
        return scalars[code]
    if code.startswith("("):
        return types.Tuple(tuple(_numba_type(c.strip()) for c in code.strip("()").split(",")))
    dtype = {"F": types.float64, "I": types.int64, "B": types.boolean}[code[0]]
    return types.Array(dtype, int(code[1]), "C", readonly=code.endswith("r"))


def _trampoline(dispatcher: Any, n_args: int) -> Callable[..., Any]:
    """``def f(a0, ..., an): return kernel(a0, ..., an)``: numba compiles ``kernel`` with its own options."""
    names = ", ".join(f"a{i}" for i in range(n_args))
    namespace: dict[str, Any] = {"kernel": dispatcher}
    exec(f"def trampoline({names}):\n    return kernel({names})\n", namespace)  # our own source, two lines
    return namespace["trampoline"]


def _compile_module(dispatchers: dict[str, Any], out: Path) -> None:
    """Compile the trampolines of every export into the extension module ``out`` (atomic rename)."""
    import tempfile

    from numba.pycc import CC

    cc = CC(out.name.split(".")[0])
    cc.verbose = False
    cc.target_cpu = ""  # the generic CPU of the architecture: portable, and the same results
    # numba's C runtime (NRT, helpers) without the typed-container sources no kernel here uses, built
    # -O1 without debug information: about 1 s of the C compiler instead of 5 s
    cc._mixin_sources = [s for s in cc._mixin_sources if s == "modulemixin.c"] or cc._mixin_sources
    cc._extra_cflags = {"posix": ["-O1", "-g0"]}
    with tempfile.TemporaryDirectory(dir=out.parent, prefix=".build-") as tmp:
        cc.output_dir = tmp
        for name, (args, result) in SIGNATURES.items():
            signature = _numba_type(result)(*_argument_types(name))
            cc.export(name, signature)(_trampoline(dispatchers[name], len(args.split())))
        cc.compile()
        built = Path(tmp) / cc.output_file
        module = _import(built)  # it loads and has every export before anyone else may load it
        missing = [name for name in SIGNATURES if not hasattr(module, name)]
        if missing:
            raise RuntimeError(f"the compiled module lacks {missing}")
        os.replace(built, out)


class _FileLock:
    """An exclusive ``flock`` on a file; ``acquired`` is False when ``blocking`` is and it is held.

    Where locks do not work (no ``fcntl``, a file system without them) it is always acquired: the
    module is renamed into place atomically and numba's cache tolerates concurrent writers, so the
    worst case is work done twice.
    """

    def __init__(self, path: Path, blocking: bool = True) -> None:
        self.path, self.blocking = path, blocking
        self.handle: Any = None
        self.acquired = False

    def __enter__(self) -> _FileLock:
        try:
            import fcntl

            self.handle = open(self.path, "a")  # held until __exit__
            fcntl.flock(self.handle, fcntl.LOCK_EX | (0 if self.blocking else fcntl.LOCK_NB))
            self.acquired = True
        except BlockingIOError:
            self.acquired = False
        except (OSError, ImportError):
            self.acquired = True
        return self

    def __exit__(self, *exc: object) -> None:
        if self.handle is not None:
            self.handle.close()  # closing releases the lock


def _main(argv: list[str]) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m gelato.geometry.kernel_cache", description=__doc__)
    parser.add_argument("--build", action="store_true", help=argparse.SUPPRESS)  # the builder process
    parser.add_argument("--force", action="store_true", help="rebuild even if the module exists")
    args = parser.parse_args(argv)
    if args.build:  # the builder's log (build.log in the cache folder): each kernel's time
        logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
        logger.setLevel(logging.DEBUG)
        return _builder()
    if not enabled():
        print(status())
        return 1
    build(force=args.force)
    print(status())
    return 0 if module_path().exists() else 1


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
