#!/usr/bin/env sh
# Set up shcsnake on a machine with only Python 3.11: a virtual environment in .venv with
# every dependency pinned by requirements.lock, the package installed in editable mode,
# and (best effort) ffmpeg for the supplementary videos. Idempotent: a second run with an
# unchanged lock file does nothing.
set -eu
cd "$(dirname "$0")/.."
PY="${PYTHON:-python3}"
VENV="${VENV:-.venv}"
if [ ! -x "$VENV/bin/python" ]; then
  "$PY" -m venv "$VENV"
fi
STAMP="$VENV/.shcsnake-lock"
if [ ! -f "$STAMP" ] || ! cmp -s requirements.lock "$STAMP"; then
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r requirements.lock
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps -e .
  cp requirements.lock "$STAMP"
fi
# ffmpeg renders the MP4 videos (`shcsnake animate`); without it they fall back to GIF.
if ! command -v ffmpeg >/dev/null 2>&1 && command -v apt-get >/dev/null 2>&1 \
   && [ "$(id -u)" = 0 ] && [ "${SHCSNAKE_NO_FFMPEG:-0}" != 1 ]; then
  (timeout 300 apt-get update -qq >/dev/null 2>&1 \
   && timeout 300 apt-get install -y -qq ffmpeg >/dev/null 2>&1) \
   || echo "bootstrap: ffmpeg not installed; videos will be GIFs" >&2
fi
echo "bootstrap: ready ($("$VENV/bin/python" -c 'import shcsnake; print("shcsnake", shcsnake.__version__)'))"
