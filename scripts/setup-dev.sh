#!/usr/bin/env bash
# Install gelato with every extra (perception, llm, dev) for development and testing.
# Open3D's Linux wheel links libusb-1.0.so.0. The perception extra ships it (the libusb-package wheel,
# which gelato/perception/_deps.py loads before Open3D), so gelato itself needs no system package.
# A few tests and benchmarks import open3d directly, without that preload; for them the system's
# libusb-1.0-0 is still installed, but only when a plain `import open3d` fails after the install.
# The web viewer's browser tests drive Debian's chromium (playwright cannot download its own browser
# here); install it when no chromium is found.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}

need_chromium() {
  [ "$(uname -s)" = "Linux" ] || return 1
  command -v chromium >/dev/null 2>&1 && return 1
  command -v chromium-browser >/dev/null 2>&1 && return 1
  return 0
}

if need_chromium; then
  if command -v apt-get >/dev/null 2>&1; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    echo "setup-dev: installing chromium (the web viewer's browser tests)" >&2
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium >/dev/null
  else
    echo "setup-dev: the browser tests need chromium; install it with your system's package manager" >&2
  fi
fi

"$PYTHON" -m pip install --disable-pip-version-check -q -e '.[all]'

open3d_loads() {  # plain import, as tests/perception/conftest.py's importorskip does
  "$PYTHON" -c 'import open3d' >/dev/null 2>&1
}

if [ "$(uname -s)" = "Linux" ] && ! open3d_loads; then
  if command -v apt-get >/dev/null 2>&1; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    echo "setup-dev: a plain 'import open3d' fails; installing libusb-1.0-0 and libgomp1" >&2
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq libusb-1.0-0 libgomp1 >/dev/null
  else
    echo "setup-dev: a plain 'import open3d' fails; install libusb-1.0 with your system's package manager" >&2
  fi
fi

# `gelato simulate --video` renders off-screen through EGL (MuJoCo's Renderer with MUJOCO_GL=egl, which
# gelato sets when it is unset). What a render loads (checked in /proc/self/maps): the glvnd EGL loader
# (libegl1), Mesa's EGL vendor (libegl-mesa0), Mesa's drivers, llvmpipe among them for machines without
# a GPU (libgl1-mesa-dri), and libOpenGL (libopengl0, which PyOpenGL loads). Installed only when a fresh
# process cannot render a frame, and then only the packages that are missing.
egl_renders() {
  MUJOCO_GL=egl "$PYTHON" -c 'import mujoco
r = mujoco.Renderer(mujoco.MjModel.from_xml_string("<mujoco/>"), 16, 16)
r.render()' >/dev/null 2>&1
}

if [ "$(uname -s)" = "Linux" ] && ! egl_renders; then
  if command -v apt-get >/dev/null 2>&1 && command -v dpkg >/dev/null 2>&1; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    missing=()
    for pkg in libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0; do
      dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
    done
    if [ "${#missing[@]}" -gt 0 ]; then
      echo "setup-dev: MuJoCo cannot render off-screen; installing ${missing[*]}" >&2
      $SUDO apt-get update -qq
      DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
    else
      echo "setup-dev: MuJoCo cannot render off-screen although the EGL packages are installed" >&2
    fi
  else
    echo "setup-dev: 'gelato simulate --video' needs EGL (libEGL, Mesa); install it with your system's package manager" >&2
  fi
fi
