"""Random vs_3_0 and ps_3_0 programs lowered to the VM against an independent oracle: the D3D9 model
interpreted one lane at a time in plain Python (lane_interp.py), where flow control is plain
control flow. Only exactly-rounded instructions are generated, so the VM's outputs must match
the oracle's bit for bit (NaNs compared as NaN): masks, breaks, predication, calls, aL
addressing and every arithmetic rule involved are checked against a second implementation."""
import numpy as np
import pytest

from d3d9emu._ffi import lib as R
from d3d9emu.vm.lower import lower
from lane_interp import run_lanes
from test_lower_random import program_of, random_vs
from vmkit import SPECIALS, canonical_nans


@pytest.mark.parametrize("ps", [False, True], ids=["vs_3_0", "ps_3_0"])
@pytest.mark.parametrize("seed", range(30))
def test_vm_matches_the_lane_oracle(seed, ps):
    prog = program_of(random_vs(1000 + seed, exact=True, ps=ps))
    low = lower(prog)
    rng = np.random.default_rng(seed)
    n = 16
    inputs = {}
    for j in range(3):
        for c in range(4):
            vals = (rng.standard_normal(n) * 3).astype(np.float32)
            special = rng.random(n) < 0.2
            vals[special] = rng.choice(SPECIALS, int(special.sum()))
            inputs[(R.D3DSPR_INPUT, j, c)] = vals
    f = rng.standard_normal((8, 4)).astype(np.float32)
    b = [int(rng.integers(0, 2)), int(rng.integers(0, 2))]
    out, kill = low.run(inputs, f=f, b=b, n=n)
    fa, ia, ba = low.uniforms(f, None, b)
    lanes = run_lanes(prog, inputs, fa, ia, ba, n)
    assert list(kill) == [k for _, k in lanes]
    for key, got in out.items():
        rt, idx, c = key
        want = np.array([regs.get((rt, idx), [np.float32(0)] * 4)[c] for regs, _ in lanes], np.float32)
        assert np.array_equal(canonical_nans(got), canonical_nans(want)), (key, got, want)
