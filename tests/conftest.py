"""Shared test fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
DATA_DIR = REPO_ROOT / "tests" / "data"
NTU_DIR = DATA_DIR / "ntu"
NTU_POINTING_DIR = DATA_DIR / "ntu-pointing"


@pytest.fixture
def ntu_files() -> list[Path]:
    """The real Kinect v2 NTU RGB+D negatives (everyday actions) the repository carries."""
    files = sorted(NTU_DIR.glob("*.skeleton"))
    assert files, f"NTU samples missing from {NTU_DIR}"
    return files


@pytest.fixture
def ntu_pointing_files() -> list[Path]:
    """The real NTU RGB+D pointing recordings (action A031) the repository carries."""
    files = sorted(NTU_POINTING_DIR.glob("*.skeleton"))
    assert files, f"NTU pointing recordings missing from {NTU_POINTING_DIR}"
    return files
