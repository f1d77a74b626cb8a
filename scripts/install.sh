#!/usr/bin/env bash
# Install dooropen from this checkout, on a stock Debian 12 / Ubuntu 24.04 (only `python3`, whose
# system pip refuses to install: PEP 668) as well as inside a venv or conda environment.
#
#   1. `.venv` in this checkout becomes the Python environment of dooropen:
#      - inside an active, writable venv or conda environment ($VIRTUAL_ENV, $CONDA_PREFIX),
#        `.venv` is a link to it and dooropen is installed there;
#      - otherwise `.venv` is a new venv made by `python3 -m venv` (kept and reused next time).
#   2. Debian's EGL/Mesa libraries for headless rendering (video, pictures) and, if `python3`
#      cannot make a venv yet, its `python3.X-venv` package, with apt-get (`sudo` when not root).
#   3. The package, editable, with its test and plotting extras: pip install -e ".[test]".
#
# Afterwards `.venv/bin/python` runs everything, in every case:
#   .venv/bin/python examples/open_door.py     .venv/bin/python -m pytest -q
#   .venv/bin/dooropen open --help             (or `. .venv/bin/activate` first)
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=.venv
say() { echo "install.sh: $*" >&2; }
die() {
  say "$*"
  exit 1
}
new_enough() { "$1" -c 'import sys; sys.exit(sys.version_info < (3, 10))' 2>/dev/null; }

# 1. Which environment.
active="${VIRTUAL_ENV:-${CONDA_PREFIX:-}}"
if [ -n "$active" ] && ! { [ -d "$active" ] && [ -w "$active" ]; }; then
  say "the active environment $active is not a writable directory: making $VENV instead"
  active=""
fi
make_venv=""
if [ -n "$active" ]; then
  [ -x "$active/bin/python" ] || die "the active environment $active has no bin/python"
  if [ -e "$VENV" ] && [ ! -L "$VENV" ] && [ "$(cd "$VENV" && pwd -P)" != "$(cd "$active" && pwd -P)" ]; then
    die "$VENV is a directory, not the active environment $active: remove it (rm -rf $VENV) or deactivate $active"
  fi
  [ -L "$VENV" ] && rm "$VENV"
  [ -e "$VENV" ] || ln -s "$active" "$VENV"
  PY="$active/bin/python"
elif [ -x "$VENV/bin/python" ]; then
  PY="$VENV/bin/python"
else
  if [ -L "$VENV" ]; then rm "$VENV"; fi # a link to an environment that is gone
  [ -e "$VENV" ] && die "$VENV exists but has no bin/python: remove it (rm -rf $VENV) and run again"
  BASE="$(command -v python3 || command -v python || true)"
  [ -n "$BASE" ] || die "no python3 on the PATH: install Python >= 3.10 (apt-get install python3)"
  make_venv=1
  PY="$VENV/bin/python"
fi
if [ -z "$make_venv" ]; then
  new_enough "$PY" || die "$PY is $("$PY" -V 2>&1); dooropen needs Python >= 3.10"
else
  new_enough "$BASE" || die "$BASE is $("$BASE" -V 2>&1); dooropen needs Python >= 3.10"
fi

# 2. System libraries.
packages=(libegl1 libegl-mesa0 libgl1-mesa-dri)
if [ -n "$make_venv" ] && ! "$BASE" -c 'import ensurepip, venv' 2>/dev/null; then
  # Debian and Ubuntu ship venv's pip bootstrap separately, as python3.X-venv.
  packages+=("python$("$BASE" -c 'import sys; print("%d.%d" % sys.version_info[:2])')-venv")
fi
if command -v apt-get >/dev/null 2>&1; then
  SUDO=""
  if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
else
  say "no apt-get here: install ${packages[*]} (or your system's EGL + Mesa) yourself for offscreen video"
fi

# 3. The environment and the package.
if [ -n "$make_venv" ]; then
  say "making $VENV with $BASE ($("$BASE" -V 2>&1))"
  "$BASE" -m venv "$VENV"
fi
say "installing dooropen into $VENV ($("$PY" -V 2>&1), $("$PY" -c 'import sys; print(sys.prefix)'))"
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_ROOT_USER_ACTION=ignore
"$PY" -m pip install -q -e ".[test]"
say "done: run $VENV/bin/python examples/open_door.py and $VENV/bin/python -m pytest -q"
