"""The project's device test suites, run again on the reference device.

Each module listed below is imported a second time with ``helpers.make_device`` creating
D3DDEVTYPE_REF devices (and the ``device`` fixture of tests/ref/conftest.py giving one), and its
tests are collected here under the same names. A test that passes on the C device and fails
here is a disagreement between the two pipelines (or a test that depends on the C device).
"""
import functools
import importlib.util
import sys

import helpers
from d3d9emu import D3DDEVTYPE_REF

SUITES = ["raster.test_coverage", "raster.test_depth", "raster.test_shading"]


def _load_on_ref(name):
    spec = importlib.util.find_spec(name)
    module = importlib.util.module_from_spec(spec)
    original = helpers.make_device
    helpers.make_device = functools.partial(original, devtype=D3DDEVTYPE_REF)
    try:
        spec.loader.exec_module(module)
    finally:
        helpers.make_device = original
    return module


for _name in SUITES:
    _module = _load_on_ref(_name)
    _prefix = _name.replace(".", "_").replace("test_", "")
    for _attr, _value in vars(_module).items():
        if _attr.startswith("test_") and callable(_value):
            globals()["test_%s__%s" % (_prefix, _attr[5:])] = _value


def test_the_suites_really_run_on_ref(device):
    # guard for the mechanism above: both ways a suite gets a device give a REF device
    for name in SUITES:
        assert sys.modules.get(name) is None or sys.modules[name].make_device is helpers.make_device
        assert _load_on_ref(name).make_device().is_reference
    assert device.is_reference
