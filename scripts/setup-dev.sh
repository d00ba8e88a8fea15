#!/usr/bin/env bash
# Install gelato with every extra (perception, llm, dev) for development and testing.
# Open3D's Linux wheel needs the system library libusb-1.0; install it when it is missing.
# The web viewer's browser tests drive Debian's chromium (playwright cannot download its own browser
# here); install it when no chromium is found.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}

need_libusb() {
  [ "$(uname -s)" = "Linux" ] || return 1
  ldconfig -p 2>/dev/null | grep -q "libusb-1.0.so.0" && return 1
  return 0
}

if need_libusb; then
  if command -v apt-get >/dev/null 2>&1; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    echo "setup-dev: installing libusb-1.0-0 (needed by Open3D)" >&2
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq libusb-1.0-0 libgomp1 >/dev/null
  else
    echo "setup-dev: Open3D needs libusb-1.0; install it with your system's package manager" >&2
  fi
fi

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
