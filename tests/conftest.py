import pytest

from trolleybot.sim.twin.twin import Twin


@pytest.fixture
def twin():
    """A fresh twin with the packaged configs, closed after the test."""
    t = Twin()
    yield t
    t.close()
