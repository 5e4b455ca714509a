"""d3d9emu.testing's pytest plugin, run on a small test file of its own (pytester)."""
from d3d9emu import *
from d3d9emu.testing import frame, make_device

TESTS = '''
import pytest
from d3d9emu import *

def test_device(device, devtype):
    assert device.is_reference == (devtype == D3DDEVTYPE_REF)

def test_factory(make_device):
    dev = make_device(8, 4, depth=None)
    assert dev.GetBackBuffer(0, 0).GetDesc().Width == 8 and dev.GetRenderState(D3DRS_ZENABLE) == D3DZB_FALSE

@pytest.mark.hal_only("holds the C device alone")
def test_c_only(device):
    assert not device.is_reference

@pytest.mark.parametrize("devtype", [D3DDEVTYPE_REF])
def test_own_choice(device):
    assert device.is_reference

def test_no_device():
    pass

def test_left_locked(device):
    device.GetBackBuffer(0, 0).LockRect(None, 0)
'''


def test_fixtures_run_each_test_on_hal_and_ref(pytester):
    pytester.makeconftest('pytest_plugins = ["d3d9emu.testing.plugin"]')
    pytester.makepyfile(test_plugin_use=TESTS)
    collected = pytester.runpytest("--collect-only", "-q", "-p", "no:cacheprovider")
    ids = {line.split("::")[1] for line in collected.outlines if "::" in line}
    assert ids == {"test_device[HAL]", "test_device[REF]", "test_factory[HAL]", "test_factory[REF]",
                   "test_c_only[HAL]", "test_own_choice[%d]" % D3DDEVTYPE_REF, "test_no_device", "test_left_locked[HAL]",
                   "test_left_locked[REF]"}
    result = pytester.runpytest("-q", "-p", "no:cacheprovider")
    # every test passes; the surface left locked fails the teardown on both devices
    result.assert_outcomes(passed=9, errors=2)


def test_make_device_and_frame():
    dev = make_device(16, 8, threads=1)
    assert not dev.is_reference and dev.GetRenderState(D3DRS_ZENABLE) == D3DZB_TRUE
    assert make_device(4, 4, devtype=D3DDEVTYPE_REF, depth=None).is_reference
    dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF102030, 1.0, 0)
    rgba = frame(dev)
    assert rgba.shape == (8, 16, 4) and tuple(rgba[3, 5]) == (0x10, 0x20, 0x30, 0xFF)


def test_a_projects_own_devtype_fixture_is_left_alone(pytester):
    # the plugin is loaded (entry point) in every project: it must not parametrise a devtype of theirs
    pytester.makeconftest('''
import pytest

@pytest.fixture
def devtype():
    return "theirs"
''')
    pytester.makepyfile(test_theirs='''
def test_theirs(devtype):
    assert devtype == "theirs"
''')
    result = pytester.runpytest("-q", "-p", "no:cacheprovider")
    result.assert_outcomes(passed=1)
    result.stdout.no_fnmatch_line("*[[]HAL[]]*")
