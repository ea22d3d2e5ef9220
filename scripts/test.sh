#!/usr/bin/env bash
# Set up a virtual environment with the project and its test tools, lint, run the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${ER_DVLP_VENV:-.venv}"
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --disable-pip-version-check -e '.[test]'
"$VENV/bin/python" -m er_dvlp._kernels   # compile the kernels once (cached afterwards)
"$VENV/bin/python" -m ruff check .
"$VENV/bin/python" -m pytest "$@"
