"""Optional dependencies of the perception stage, imported only when a function needs them.

``import gelato`` (and every stage above perception) works without Open3D; the first call that needs
it raises :class:`DependencyError` with the install command instead of an ``ImportError`` traceback.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from gelato.errors import GelatoError

__all__ = ["DependencyError", "require", "require_open3d"]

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
                f"{purpose} needs '{module}', which cannot load the system library libusb-1.0; "
                "on Debian/Ubuntu run 'apt-get install libusb-1.0-0'"
            ) from None
        if isinstance(exc, ModuleNotFoundError) and exc.name == module.split(".")[0]:
            raise DependencyError(f"{purpose} needs the Python package '{module}'; {hint}") from None
        raise DependencyError(f"{purpose} needs '{module}', which failed to load ({text}); {hint}") from None


def require_open3d(purpose: str = "RGB-D registration and rendering") -> ModuleType:
    """The ``open3d`` module (open3d-cpu is enough)."""
    return require("open3d", purpose)
