"""Shared test fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
SHARED_DIR = REPO_ROOT.parent / "shared"
NTU_DIR = SHARED_DIR / "data" / "ntu"


@pytest.fixture
def ntu_files() -> list[Path]:
    """The real Kinect v2 NTU RGB+D samples; skips the test where ../shared is absent."""
    files = sorted(NTU_DIR.glob("*.skeleton"))
    if not files:
        pytest.skip(f"NTU samples not found in {NTU_DIR}")
    return files
