"""Fixtures of the reference-device tests: ``device`` is a D3DDEVTYPE_REF device here."""
import pytest

from helpers import make_device
from d3d9emu import D3DDEVTYPE_REF


@pytest.fixture
def device():
    dev = make_device(devtype=D3DDEVTYPE_REF)
    yield dev
    for s in dev._back_buffers + ([dev._auto_depth] if dev._auto_depth else []):
        assert not s._locked, "a surface was left locked"


@pytest.fixture
def ref_device():
    return make_device(devtype=D3DDEVTYPE_REF)
