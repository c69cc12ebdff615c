"""pytest fixtures: the real server (tests/integration/mmsim_harness.py starts `mmsim serve` on a
free loopback port; the binary is $MMSIM, default build/mmsim) and the repository's root."""
from __future__ import annotations

import os
import pathlib
import sys
from typing import Iterator

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "tests" / "integration"))
os.environ.setdefault("MMSIM", str(ROOT / "build" / "mmsim"))

from mmsim_harness import Server  # noqa: E402


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def server() -> Iterator[Server]:
    with Server("--scenario", "scenarios/paper.json", "--scenario-dir", "scenarios",
                mmsim=os.environ["MMSIM"]) as srv:
        yield srv
