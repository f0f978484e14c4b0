#!/bin/sh
# The project's Python: the virtual environment scripts/setup.sh makes (.venv/ in the repository, with
# the pinned packages of scripts/requirements.txt and Debian's numpy and matplotlib), else the system's
# python3 (a machine set up by hand). Usage: scripts/python.sh [PYTHON ARGS] SCRIPT.py ARGS...
root=$(CDPATH= cd -- "$(dirname -- "$0")/.." && pwd)
if [ -x "$root/.venv/bin/python" ]; then
  exec "$root/.venv/bin/python" "$@"
fi
exec python3 "$@"
