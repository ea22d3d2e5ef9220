from __future__ import annotations

import os
import re
from pathlib import Path

import pytest
from hypothesis import settings

import er_dvlp.testing  # noqa: F401  (registers the profiles quick, ci, thorough)

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = ROOT / "tutorial" / "robots"

settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture
def robots_dir() -> Path:
    return ROBOTS


def stderr_lines(err: str) -> list[str]:
    """The lines of standard error but the one-time notes of kernel compilation (a test
    run that compiles the kernels first prints them wherever they are loaded)."""
    return [x for x in err.strip().splitlines()
            if not re.match(r"er-dvlp: (compiling kernels, once|kernels \w+ compiled in)", x)]
