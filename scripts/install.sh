#!/usr/bin/env bash
# Install everything dooropen needs on a fresh Debian/Ubuntu machine with Python >= 3.10:
# the Debian EGL libraries for headless rendering (video, pictures), then the package with its
# test and visualisation extras (editable, from this checkout).
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
if command -v apt-get >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends libegl1 libegl-mesa0 libgl1-mesa-dri >/dev/null
else
  echo "install.sh: no apt-get here; install EGL + Mesa yourself for offscreen video" >&2
fi
python -m pip install -q --disable-pip-version-check --root-user-action=ignore -e ".[test]"
