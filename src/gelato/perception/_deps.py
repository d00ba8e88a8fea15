"""Optional dependencies of the perception stage, imported only when a function needs them.

``import gelato`` (and every stage above perception) works without Open3D; the first call that needs
it raises :class:`DependencyError` with the install command instead of an ``ImportError`` traceback.

Open3D's Linux wheel links the system library ``libusb-1.0.so.0``, which minimal images lack. The
perception extra installs ``libusb-package``, whose wheel ships that library; :func:`require_open3d`
loads it (``RTLD_GLOBAL``) before importing Open3D, so the dynamic loader finds ``libusb-1.0.so.0``
already in the process and never searches the system for it.
"""

from __future__ import annotations

import ctypes
import importlib
import logging
import sys
from types import ModuleType

from gelato.errors import GelatoError

__all__ = ["DependencyError", "require", "require_open3d"]

_LOG = logging.getLogger(__name__)

_INSTALL_HINT = "install the perception extra: pip install 'gelato[perception]'"


class DependencyError(GelatoError):
    """An optional package (Open3D, Pillow, a plug-in's model library) is missing or cannot load."""


def require(module: str, purpose: str, hint: str = _INSTALL_HINT) -> ModuleType:
    """Import ``module`` or raise :class:`DependencyError` saying what it is for and how to get it."""
    try:
        return importlib.import_module(module)
    except (ImportError, OSError) as exc:
        text = str(exc)
        if "libusb" in text:  # Open3D's wheel links libusb, which minimal Linux images lack
            raise DependencyError(
                f"{purpose} needs '{module}', which cannot load libusb-1.0; "
                "reinstall the perception extra (it ships libusb in the libusb-package wheel: "
                "pip install 'gelato[perception]') or, on Debian/Ubuntu, run 'apt-get install libusb-1.0-0'"
            ) from None
        if isinstance(exc, ModuleNotFoundError) and exc.name == module.split(".")[0]:
            raise DependencyError(f"{purpose} needs the Python package '{module}'; {hint}") from None
        raise DependencyError(f"{purpose} needs '{module}', which failed to load ({text}); {hint}") from None


def require_open3d(purpose: str = "RGB-D registration and rendering") -> ModuleType:
    """The ``open3d`` module (open3d-cpu is enough), with libusb-1.0 loaded from its wheel first."""
    if "open3d" not in sys.modules:
        _preload_libusb()
    return require("open3d", purpose)


def _preload_libusb() -> None:
    """Load the ``libusb-1.0.so.0`` of the ``libusb-package`` wheel into the process (Linux only).

    A library loaded with ``RTLD_GLOBAL`` satisfies a later ``DT_NEEDED`` of the same soname, so
    Open3D then links against this copy whether or not the system has one. Without the package (an
    install that skipped the extra, another platform) nothing is done and the system library is used.
    """
    if not sys.platform.startswith("linux"):
        return
    try:
        import libusb_package
    except ImportError:
        return
    path = libusb_package.get_library_path()
    if path is None:
        return
    try:
        ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
    except OSError as exc:  # a broken copy: fall back to the system's library, if there is one
        _LOG.warning("cannot load libusb from libusb-package (%s); trying the system's libusb-1.0", exc)
