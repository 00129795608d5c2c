import pytest

from rlv_takeoff.config import load_vehicle


@pytest.fixture(scope="session")
def vehicle():
    """The shipped default vehicle."""
    return load_vehicle()
