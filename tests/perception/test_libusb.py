"""Open3D on a machine without the system libusb-1.0: the perception extra's own copy is loaded first.

Each test runs its commands in a child process inside a fresh mount namespace (``unshare -m``) where
every ``libusb-1.0.so*`` of the system is hidden by a read-only overlay with whiteouts over its
folder: to the dynamic loader the library is simply absent ("cannot open shared object file"), as on
a minimal image. Nothing outside the child's namespace changes, and the namespace ends with it. The
tests need root (or an unprivileged user namespace) and skip, saying so, where that is not allowed.
"""

from __future__ import annotations

import glob
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("open3d")
pytest.importorskip("libusb_package")
pytestmark = pytest.mark.perception

if not sys.platform.startswith("linux"):
    pytest.skip("libusb-package's preload is for Open3D's Linux wheels", allow_module_level=True)

#: the loader's default folders and the multiarch ones (the cache, ``ldconfig -p``, adds the rest)
_SYSTEM_GLOBS = tuple(
    f"{root}/{sub}libusb-1.0.so*" for root in ("/lib*", "/usr/lib*", "/usr/local/lib*") for sub in ("", "*/")
)


def _system_libusb() -> dict[str, list[str]]:
    """The system's libusb files, by real folder (what must be hidden)."""
    found: set[str] = set()
    for pattern in _SYSTEM_GLOBS:
        found.update(glob.glob(pattern))
    ldconfig = shutil.which("ldconfig") or "/sbin/ldconfig"
    if os.path.exists(ldconfig):
        listing = subprocess.run([ldconfig, "-p"], capture_output=True, text=True, check=False).stdout
        found.update(line.split("=>")[-1].strip() for line in listing.splitlines() if "libusb-1.0" in line)
    folders: dict[str, list[str]] = {}
    for path in sorted(found):
        if not os.path.lexists(path):
            continue
        folder = os.path.realpath(os.path.dirname(path))
        folders.setdefault(folder, [])
        for name in (os.path.basename(path), os.path.basename(os.path.realpath(path))):
            if name not in folders[folder]:
                folders[folder].append(name)
    return folders


def _hiding_script(folders: dict[str, list[str]], scratch: Path) -> str:
    """Shell lines (run inside the new namespace) that whiteout every file of ``folders``."""
    lines = ["set -e", "mount --make-rprivate /", f"mount -t tmpfs gelato-test {shlex.quote(str(scratch))}"]
    for index, (folder, names) in enumerate(folders.items()):
        layer = scratch / f"layer{index}"
        lines.append(f"mkdir {shlex.quote(str(layer))}")
        lines += [f"mknod {shlex.quote(str(layer / name))} c 0 0" for name in names]  # overlay whiteouts
        lines.append(f"mount -t overlay gelato-test -o lowerdir={layer}:{folder} {shlex.quote(folder)}")
    return "\n".join(lines)


def _run_hidden(tmp_path: Path, command: list[str]) -> subprocess.CompletedProcess[str]:
    """Run ``command`` in a mount namespace where the system's libusb-1.0 cannot be found."""
    if shutil.which("unshare") is None:
        pytest.skip("needs util-linux's unshare to hide the system libusb in a mount namespace")
    scratch = tmp_path / "hide"
    scratch.mkdir(exist_ok=True)
    script = _hiding_script(_system_libusb(), scratch) + '\nexec "$@"'
    probe = subprocess.run(
        ["unshare", "-m", "sh", "-c", script, "sh", "true"], capture_output=True, text=True
    )
    if probe.returncode != 0:
        pytest.skip(f"cannot make a mount namespace that hides libusb here: {probe.stderr.strip()}")
    return subprocess.run(
        ["unshare", "-m", "sh", "-c", script, "sh", *command],
        capture_output=True,
        text=True,
        timeout=600,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )


def test_the_hidden_library_is_really_missing(tmp_path: Path) -> None:
    """The harness itself: without gelato's preload, neither the loader nor Open3D finds libusb."""
    code = (
        "import ctypes\n"
        "try:\n    ctypes.CDLL('libusb-1.0.so.0')\nexcept OSError as e:\n    print('no system libusb:', e)\n"
        "import open3d\n"
    )
    done = _run_hidden(tmp_path, [sys.executable, "-c", code])
    assert "no system libusb" in done.stdout, done.stdout + done.stderr
    assert done.returncode != 0 and "libusb-1.0.so.0: cannot open shared object file" in done.stderr


def test_require_open3d_loads_the_wheels_libusb(tmp_path: Path) -> None:
    code = (
        "from gelato.perception._deps import require_open3d\n"
        "o3d = require_open3d()\n"
        "maps = open('/proc/self/maps').read()\n"
        "print('libusb_package' in maps and 'libusb-1.0.so' in maps, o3d.__version__)\n"
    )
    done = _run_hidden(tmp_path, [sys.executable, "-c", code])
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("True "), done.stdout


def test_without_libusb_package_the_error_is_one_sentence(tmp_path: Path) -> None:
    code = (
        "import sys\n"
        "sys.modules['libusb_package'] = None  # as if the extra had not installed it\n"
        "from gelato.perception._deps import DependencyError, require_open3d\n"
        "try:\n    require_open3d()\nexcept DependencyError as e:\n    print(e)\n"
    )
    done = _run_hidden(tmp_path, [sys.executable, "-c", code])
    assert done.returncode == 0, done.stderr
    assert "cannot load libusb-1.0" in done.stdout and "pip install 'gelato[perception]'" in done.stdout


def test_gelato_render_and_register_without_the_system_libusb(tmp_path: Path) -> None:
    from gelato.scene import load_scene, save_scene
    from tests.perception.conftest import known_scene

    save_scene(known_scene(), tmp_path / "scene.json")
    views, out = tmp_path / "views", tmp_path / "registered.json"
    gelato = [sys.executable, "-m", "gelato"]
    render = [*gelato, "render", str(tmp_path / "scene.json"), "--out", str(views), "--cameras", "2"]
    render += ["--masks", "--width", "320", "--height", "240", "--fx", "307.5", "--azimuth", "20"]
    done = _run_hidden(tmp_path, render)
    assert done.returncode == 0, done.stderr
    done = _run_hidden(tmp_path, [*gelato, "register", str(views), "--out", str(out)])
    assert done.returncode == 0, done.stderr
    assert set(load_scene(out).names) >= {"table", "red bowl", "blue box", "orange ball", "green cone"}
