"""numba's ``njit``, deferred: kernels are declared at import and handed to numba on first use.

Importing numba takes about 0.4 s and its first compile or cache load another 0.8 s (it builds its
whole compiler context even to load one cached kernel). A process whose kernels all come from the
ahead-of-time compiled module of :mod:`gelato.geometry.kernel_cache` never pays either. So the kernel
modules decorate with :func:`njit` from here, which returns a :class:`Kernel` holding the Python
function and numba's options:

* calling a kernel that has an ahead-of-time twin (``export=``) runs the twin when the arguments have
  exactly the types it was compiled for, and numba's dispatcher otherwise;
* anything else — calling another kernel, asking for ``.py_func`` or ``.signatures`` — runs
  :func:`materialize` first: numba is imported, every kernel declared so far becomes a real numba
  dispatcher (``numba.njit(**options)(py_func)``, the same decoration as at import), and the proxies
  are replaced by their dispatchers in the namespaces of the modules that declared them, so compiled
  callers see compiled callees. The exported kernels keep their proxies there (Python calls them; no
  kernel calls them) and numba is told how to type a proxy anyway. Kernels declared afterwards are
  numba dispatchers at once.

Nothing about the compiled code changes: numba sees the same functions with the same options, and its
on-disk cache (``cache=True``) works as before.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable
from types import ModuleType
from typing import Any

__all__ = ["Kernel", "exported", "materialize", "njit", "prange"]

_LOCK = threading.RLock()
_KERNELS: list[Kernel] = []
_EXPORTS: dict[str, Kernel] = {}
_numba: ModuleType | None = None


def prange(*args: int) -> range:
    """Stand-in for ``numba.prange`` until numba is imported (:func:`materialize` swaps it in)."""
    return range(*args)


class Kernel:
    """A kernel declared with :func:`njit`: its Python function, numba's options, its AOT twin's name."""

    def __init__(self, py_func: Callable[..., Any], options: dict[str, Any], export: str | None) -> None:
        functools.update_wrapper(self, py_func)
        self.py_func = py_func
        self.options = options
        self.export = export
        self._dispatcher: Any = None

    @property
    def dispatcher(self) -> Any:
        """The numba dispatcher of this kernel (imports numba on first use)."""
        if self._dispatcher is None:
            materialize()
        return self._dispatcher

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        if self.export is not None and not kwargs:
            cache = _kernel_cache()
            twin = cache.lookup(self.export, args)
            if twin is not None:
                return twin(*args)
            args = cache.jit_arguments(self.export, args)
        return self.dispatcher(*args, **kwargs)

    def __getattr__(self, name: str) -> Any:  # .py_func is an attribute; .signatures etc. come from numba
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.dispatcher, name)

    def __repr__(self) -> str:
        state = "numba" if self._dispatcher is not None else "not yet compiled"
        return f"<gelato kernel {self.py_func.__module__}.{self.py_func.__qualname__} ({state})>"


@functools.cache
def _kernel_cache() -> ModuleType:
    from gelato.geometry import kernel_cache  # loaded when an exported kernel is first called

    return kernel_cache


def njit(*args: Any, export: str | None = None, **options: Any) -> Callable[[Callable[..., Any]], Any] | Any:
    """``numba.njit`` with the same options, deferred (see the module docstring).

    ``export`` names the kernel's ahead-of-time twin in :mod:`gelato.geometry.kernel_cache`.
    """
    if args and callable(args[0]) and len(args) == 1:
        return njit(export=export, **options)(args[0])
    if args:
        raise TypeError("gelato's njit takes no positional signatures (they would compile at import)")

    def decorate(func: Callable[..., Any]) -> Any:
        with _LOCK:
            if _numba is not None and export is None:
                return _numba.njit(**options)(func)
            kernel = Kernel(func, options, export)
            if _numba is not None:
                kernel._dispatcher = _numba.njit(**options)(func)
            _KERNELS.append(kernel)
            if export is not None:
                _EXPORTS[export] = kernel
            return kernel

    return decorate


def exported() -> dict[str, Kernel]:
    """The kernels declared with an ``export`` name so far, by that name."""
    return dict(_EXPORTS)


def materialize() -> ModuleType:
    """Import numba and turn every declared kernel into its numba dispatcher (idempotent)."""
    global _numba
    if _numba is not None:
        return _numba
    with _LOCK:
        if _numba is not None:
            return _numba
        import numba
        from numba.extending import typeof_impl

        @typeof_impl.register(Kernel)
        def _typeof_kernel(val: Kernel, c: Any) -> Any:  # a proxy named inside a kernel types as numba's
            return numba.typeof(val.dispatcher, c.purpose)

        for kernel in _KERNELS:
            if kernel._dispatcher is None:
                kernel._dispatcher = numba.njit(**kernel.options)(kernel.py_func)
        namespaces = {id(k.py_func.__globals__): k.py_func.__globals__ for k in _KERNELS}
        for namespace in namespaces.values():
            for name, value in list(namespace.items()):
                if value is prange:
                    namespace[name] = numba.prange
                elif isinstance(value, Kernel) and value.export is None:
                    namespace[name] = value._dispatcher
        _numba = numba
        return numba
