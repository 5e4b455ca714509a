"""Shared fixtures: a fresh headless device per test, checked clean on teardown."""
import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))

from helpers import make_device  # noqa: E402


@pytest.fixture
def device():
    dev = make_device()
    yield dev
    # moderngl-style: nothing may be left locked when a test ends
    for s in dev._back_buffers + ([dev._auto_depth] if dev._auto_depth else []):
        assert not s._locked, "a surface was left locked"


def pytest_addoption(parser):
    parser.addoption("--update-golden", action="store_true", default=False,
                     help="rewrite tests/golden/expected/*.png from the current output (review them!)")
