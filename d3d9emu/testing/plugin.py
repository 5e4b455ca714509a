"""The pytest plugin of d3d9emu.testing: devices of the test's type, HAL and REF.

A test that asks for ``device`` (a 64x64 device, as ``make_device()`` makes it), ``make_device``
(the factory, with the test's device type as default) or ``devtype`` runs twice, on the C
device (``[HAL]``) and on the reference device (``[REF]``): a test that passes on one and fails
on the other is a disagreement between the pipelines (or a test that depends on one of them).
``@pytest.mark.hal_only("why")`` keeps a test on the C device alone, ``@pytest.mark.ref_only("why")``
on the reference device alone (the shader tests use it, with the reason ``SHADERS_REF_ONLY``,
until the C device runs shaders). A test that parametrises
``devtype`` itself gets what it asks for. Every device made through the fixtures must have no
surface left locked when the test ends.

Golden images: the ``assert_frame`` fixture is ``assert_frame_matches`` with golden paths taken
relative to the test file's folder and failure images written to
``--d3d9emu-diff-dir``/<test>/ (default ``frame-diffs`` under the rootdir);
``--d3d9emu-update-goldens`` rewrites the goldens instead of comparing (listed at the end of
the run: review them before committing).

Installed d3d9emu registers this module as a pytest plugin (entry point ``pytest11``), so any
project's tests have the fixtures; ``-p no:d3d9emu.testing.plugin`` turns it off.
"""
import os
import re

import pytest

from .._ffi import lib
from .devices import locked_surfaces, make_device as _make_device

DEVICE_TYPES = [pytest.param(lib.D3DDEVTYPE_HAL, id="HAL"), pytest.param(lib.D3DDEVTYPE_REF, id="REF")]
#: the reason of every ``ref_only`` shader test; the HAL's shader VM integration removes the marks
SHADERS_REF_ONLY = "shaders run on the reference device only until the C shader VM joins the HAL"


def shaders_ref_only():
    """``pytest.mark.ref_only(SHADERS_REF_ONLY)`` while the C device cannot draw with shaders, and
    a mark that changes nothing once it can (a test module's ``pytestmark = shaders_ref_only()``):
    such shader tests then run on HAL and REF alike without an edit."""
    from .devices import hal_runs_shaders
    if hal_runs_shaders():
        return pytest.mark.skipif(False, reason="the C device runs shaders")
    return pytest.mark.ref_only(SHADERS_REF_ONLY)


def pytest_addoption(parser):
    group = parser.getgroup("d3d9emu")
    group.addoption("--d3d9emu-update-goldens", action="store_true", default=False,
                    help="write the golden images of assert_frame / assert_frame_matches from the frames "
                         "instead of comparing (review them before committing)")
    group.addoption("--d3d9emu-diff-dir", metavar="DIR", default=None,
                    help="where failed golden comparisons write NAME-expected/-actual/-diff.png "
                         "(default: frame-diffs under the rootdir)")


def pytest_configure(config):
    from . import golden
    config._d3d9emu_updated = []
    golden._options["update"] = config.getoption("--d3d9emu-update-goldens", False)
    diff_dir = config.getoption("--d3d9emu-diff-dir", None)
    golden._options["diff_dir"] = os.path.abspath(diff_dir) if diff_dir else os.path.join(
        str(config.rootpath), golden.DEFAULT_DIFF_DIR)
    config.addinivalue_line("markers", "hal_only(reason): run the test on the C device (HAL) only, not also "
                                       "on the reference device")
    config.addinivalue_line("markers", "ref_only(reason): run the test on the reference device (REF) only")


def _parametrised_by_test(metafunc, name):
    for mark in metafunc.definition.iter_markers("parametrize"):
        names = mark.args[0]
        names = [n.strip() for n in names.split(",")] if isinstance(names, str) else list(names)
        if name in names:
            return True
    return False


def _our_devtype(metafunc):
    """Whether the test's ``devtype`` is this plugin's fixture (not a project's own)."""
    defs = metafunc._arg2fixturedefs.get("devtype") if hasattr(metafunc, "_arg2fixturedefs") else None
    return not defs or getattr(defs[-1].func, "__module__", None) == __name__


def pytest_generate_tests(metafunc):
    if "devtype" in metafunc.fixturenames and not _parametrised_by_test(metafunc, "devtype") \
            and _our_devtype(metafunc):
        hal_only = metafunc.definition.get_closest_marker("hal_only") is not None
        ref_only = metafunc.definition.get_closest_marker("ref_only") is not None
        if hal_only and ref_only:
            raise pytest.UsageError("%s is marked both hal_only and ref_only" % metafunc.definition.nodeid)
        metafunc.parametrize("devtype", DEVICE_TYPES[:1] if hal_only else DEVICE_TYPES[1:] if ref_only
                             else DEVICE_TYPES)


@pytest.fixture
def devtype(request):
    """D3DDEVTYPE_HAL or D3DDEVTYPE_REF (pytest_generate_tests parametrises it)."""
    return request.param


@pytest.fixture
def make_device(devtype):
    """d3d9emu.testing.make_device with the test's device type as default."""
    made = []

    def make(*args, **kwargs):
        kwargs.setdefault("devtype", devtype)
        dev = _make_device(*args, **kwargs)
        made.append(dev)
        return dev
    yield make
    for dev in made:
        assert not locked_surfaces(dev), "a surface was left locked"


@pytest.fixture
def device(make_device):
    """A 64x64 A8R8G8B8 device with a D24S8 depth buffer, on the test's device type."""
    return make_device()


@pytest.fixture
def assert_frame(request):
    """assert_frame(frame, "name.png", tol=0, max_bad_fraction=0.0, update=None, alpha=False):
    d3d9emu.testing.assert_frame_matches with the golden path relative to the test file's
    folder and the failure images under the diff folder, in a folder named after the test."""
    from . import golden

    def check(frame, name, tol=0, max_bad_fraction=0.0, update=None, alpha=False):
        path = os.path.join(str(request.path.parent), os.fspath(name))
        test = re.sub(r"[^A-Za-z0-9_.=-]+", "_", request.node.nodeid).strip("_")
        diff_dir = os.path.join(golden._options["diff_dir"] or golden.DEFAULT_DIFF_DIR, test)
        writes = bool(golden._options["update"]) if update is None else update
        out = golden.assert_frame_matches(frame, path, tol, max_bad_fraction, diff_dir, update, alpha)
        if writes:
            request.config._d3d9emu_updated.append(path)
        return out
    return check


def pytest_terminal_summary(terminalreporter, config):
    updated = getattr(config, "_d3d9emu_updated", [])
    if updated:
        terminalreporter.write_sep("-", "d3d9emu: %d golden images written (review them)" % len(updated))
        for path in sorted(set(updated)):
            terminalreporter.write_line(path)
