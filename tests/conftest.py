"""Fixtures shared by the test modules."""

import pytest

from platform_suspension import excitation


@pytest.fixture(scope="session")
def record():
    """The embedded synthetic excavator-cabin record (seed 1320, 400 samples/s, 162 s)."""
    return excitation.excavator_cabin()
