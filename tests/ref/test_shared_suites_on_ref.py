"""The project's device test suites, run again on the reference device.

Each module listed below is imported a second time with ``helpers.make_device`` creating
D3DDEVTYPE_REF devices, ``golden.render_sample`` running the samples with ``--ref`` (so the
samples' golden images and probes are checked on REF too) and the ``device`` fixture of
tests/ref/conftest.py giving a REF device; its tests are collected here under the same names. A test that passes on the C device and fails
here is a disagreement between the two pipelines (or a test that depends on the C device).
"""
import functools
import importlib.util
import os
import sys

import helpers
from _pytest.fixtures import FixtureFunctionDefinition
from d3d9emu import D3DDEVTYPE_REF

TESTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUITES = ["raster/test_coverage.py", "raster/test_depth.py", "raster/test_shading.py", "raster/test_clipping.py",
          "raster/test_fragment_ops.py", "conformance/test_vertex_formats.py", "conformance/test_errors.py",
          "golden/test_samples.py", "golden/test_lighting_samples.py"]
sys.path.insert(0, os.path.join(TESTS, "golden"))
import golden  # noqa: E402  (tests/golden/golden.py: render_sample, compare_golden)


def _ref_sample(render):
    return lambda name, *args: render(name, "--ref", *args)


def _load_on_ref(name):
    """Import the test module at tests/``name`` afresh with helpers.make_device making REF devices and
    golden.render_sample rendering with --ref."""
    spec = importlib.util.spec_from_file_location("on_ref_" + name[:-3].replace("/", "_"), os.path.join(TESTS, name))
    module = importlib.util.module_from_spec(spec)
    make, render = helpers.make_device, golden.render_sample
    helpers.make_device = functools.partial(make, devtype=D3DDEVTYPE_REF)
    golden.render_sample = _ref_sample(render)
    try:
        spec.loader.exec_module(module)
    finally:
        helpers.make_device, golden.render_sample = make, render
    return module


for _name in SUITES:
    _module = _load_on_ref(_name)
    _prefix = _name[:-3].replace("/", "_").replace("test_", "")
    for _attr, _value in vars(_module).items():
        if _attr.startswith("test_") and callable(_value):
            globals()["test_%s__%s" % (_prefix, _attr[5:])] = _value
        elif isinstance(_value, FixtureFunctionDefinition) and _attr != "device":
            globals()[_attr] = _value          # the suite's own fixtures (e.g. golden's update)


def test_the_suites_really_run_on_ref(device):
    # guard for the mechanism above: both ways a suite gets a device give a REF device
    for name in SUITES:
        module = _load_on_ref(name)
        if hasattr(module, "make_device"):
            assert module.make_device().is_reference
        if hasattr(module, "render_sample"):
            assert module.render_sample.__name__ == "<lambda>"
    assert device.is_reference
