#!/usr/bin/env bash
# Set up a virtual environment with the project and its test tools, lint, run the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${ER_DVLP_VENV:-.venv}"
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --disable-pip-version-check -e '.[test]'
"$VENV/bin/python" -m er_dvlp._kernels   # compile the kernels once (cached afterwards)
"$VENV/bin/python" -m ruff check .
# the whole suite on every core (pytest-xdist, one worker per core); arguments replace
# that: `bash scripts/test.sh tests/test_host.py -x`
[ $# -gt 0 ] || set -- -n auto --dist worksteal
"$VENV/bin/python" -m pytest "$@"
