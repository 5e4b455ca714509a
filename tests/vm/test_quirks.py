"""Stage and version quirks the lowering reproduces, checked against the reference executor."""
import numpy as np
import pytest

from d3d9emu._ffi import lib as R
from refkit import compare

N = 8


@pytest.mark.parametrize("version", ["ps_1_1", "ps_1_2", "ps_1_3", "ps_1_4"])
def test_coissued_cnd_writing_rgb(version):
    # Wine visual.c cnd_test on Windows: ps_1_1 - ps_1_3 select src1 whatever r0.a holds;
    # ps_1_4 (and an uncoissued cnd) compares with 0.5
    src = """%s
def c0, 1, 0, 0, 0
def c1, 0, 1, 0, 1
mov r0, v0
mov r1.a, v1.a
+cnd r0.rgb, r0.a, c0, c1
""" % version
    if version == "ps_1_4":
        src = src.replace("cnd r0.rgb, r0.a", "cnd r0.rgb, r0")
    v0 = np.zeros((N, 4), np.float32)
    v0[:, 3] = np.linspace(0, 1, N)
    v0[:, 0] = np.linspace(1, 0, N)
    v1 = np.full((N, 4), 0.75, np.float32)
    ref, runs = compare(src, {(R.D3DSPR_INPUT, 0): v0, (R.D3DSPR_INPUT, 1): v1}, N)
    out = runs["native"][0]
    red = out[(R.D3DSPR_COLOROUT, 0, 0)]
    if version == "ps_1_4":
        assert list(red) == [1.0 if x > 0.5 else 0.0 for x in v0[:, 0]]
    else:
        assert list(red) == [1.0] * N
