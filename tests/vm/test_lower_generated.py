"""The bytecode helper's generator of valid programs (d3d9emu.shader.generate: every arithmetic
opcode of the version, relative addressing, flow control, calls, predication, texkill) through
the lowering, for every version: the optimised program computes the plain one's bits, on both
VM instantiations, and each VM program passes the C validator (Program() would raise)."""
import numpy as np
import pytest

from d3d9emu.shader.generate import VERSIONS, random_program
from d3d9emu.vm.lower import lower
from vmkit import SPECIALS, canonical_nans


def run(low, inputs, f, b, portable=False):
    n = len(next(iter(inputs.values()))) if inputs else 16
    return low.run({k: v for k, v in inputs.items() if k in low.inputs}, f=f, b=b, n=n, portable=portable)


@pytest.mark.parametrize("version", sorted(VERSIONS))
@pytest.mark.parametrize("seed", range(6))
def test_generated_programs_lower_and_agree(version, seed):
    prog = random_program(seed, version)
    fast, plain = lower(prog), lower(prog, optimize=False)
    rng = np.random.default_rng(seed)
    n = 21
    inputs = {}
    for key in set(fast.inputs) | set(plain.inputs):
        vals = (rng.standard_normal(n) * 2).astype(np.float32)
        special = rng.random(n) < 0.15
        vals[special] = rng.choice(SPECIALS, int(special.sum()))
        inputs[key] = vals
    f = rng.standard_normal((256, 4)).astype(np.float32)
    b = rng.integers(0, 2, 16)
    out, kill = run(fast, inputs, f, b)
    out_p, kill_p = run(fast, inputs, f, b, portable=True)
    ref, ref_kill = run(plain, inputs, f, b)
    assert np.array_equal(kill, kill_p) and np.array_equal(kill, ref_kill)
    assert set(out) == set(ref)
    for k in out:
        assert np.array_equal(canonical_nans(out[k]), canonical_nans(out_p[k])), k
        assert np.array_equal(canonical_nans(out[k]), canonical_nans(ref[k])), k
    assert fast.body_instructions <= plain.body_instructions
