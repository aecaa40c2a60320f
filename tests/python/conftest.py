"""Shared fixtures of the Python tests: the LWR 4+ model, random configurations, central differences."""

from pathlib import Path

import natmotion
import pytest

REPO = Path(__file__).resolve().parents[2]
LWR_URDF = REPO / "models" / "kuka_lwr4plus.urdf"


@pytest.fixture(scope="session")
def lwr_path():
    """The LWR 4+ URDF of the source tree (the wheel ships a copy: test_api checks they agree)."""
    assert LWR_URDF.is_file(), LWR_URDF
    return LWR_URDF


@pytest.fixture()
def lwr():
    return natmotion.models.lwr4plus()
