#!/usr/bin/env bash
# Set up a virtual environment and run the main job: the finished tutorial solver
# (DLL #10 Univ-DH-KUKA 6 Achsen, slot 11) on the shipped KUKA KR 125/2 in DH parameters,
# then the tutorial's last KUKA stage with its sample targets. Right after the install the
# compiled kernels are built once (numba's cache), so that no command below waits for them.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${ER_DVLP_VENV:-.venv}"
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --disable-pip-version-check -e .
"$VENV/bin/python" -m er_dvlp._kernels
"$VENV/bin/er-dvlp" ik kr125_dh --pose 1500 300 1600 20 60 10
"$VENV/bin/er-dvlp" tutorial run kuka-dh 08
