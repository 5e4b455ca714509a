"""Fixtures of the golden-image tests: the samples rendered on the test's device type, and their
golden images compared through the d3d9emu.testing plugin's ``assert_frame``."""
import pytest

import golden
from d3d9emu import D3DDEVTYPE_HAL, D3DDEVTYPE_REF


@pytest.fixture
def sample(devtype):
    """render_sample(name, *args) on the test's device type (the samples' --ref flag for REF)."""
    extra = ("--ref",) if devtype == D3DDEVTYPE_REF else ()
    return lambda name, *args: golden.render_sample(name, *args, *extra)


@pytest.fixture
def matches_golden(assert_frame, devtype, request):
    """matches_golden(frame, name, tolerance, max_bad_fraction=0): expected/<name>.png against
    the frame (at most ``tolerance`` per channel, every pixel unless max_bad_fraction allows
    some). pytest --d3d9emu-update-goldens rewrites the images from the C device's frames; the
    REF run of the same test compares against them. A test marked ref_only (a shader sample
    while the C device does not run shaders) writes them from the reference device's."""
    writes = devtype == D3DDEVTYPE_HAL or request.node.get_closest_marker("ref_only") is not None

    def check(frame, name, tolerance, max_bad_fraction=0.0):
        assert_frame(frame, "expected/%s.png" % name, tol=tolerance, max_bad_fraction=max_bad_fraction,
                     update=None if writes else False)
    return check
