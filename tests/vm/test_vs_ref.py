"""The VM against the reference executor (d3d9emu/ref/shader.py) on the bytecode helper's random
valid programs of every version (d3d9emu.shader.generate: every arithmetic opcode, source
modifiers, masks, relative addressing through a0 and aL, static and dynamic flow control, calls,
predication, texkill). The REF runs with every operation rounded to float32 (refkit.float32_rules)
and the generator leaves out the instructions whose results the table bounds rather than fixes
(exp, log, pow, lit, sincos): then the VM - optimised on both instantiations, and plain - must
give REF's bits, NaN for NaN, kill flag for kill flag. Two implementations of the rule table,
written by different helpers, agreeing per lane."""
import numpy as np
import pytest

from d3d9emu._ffi import lib as R
from d3d9emu.shader import generate as G
from d3d9emu.shader.decode import decode
from d3d9emu.shader.encode import encode
from refkit import compare, float32_rules
from vmkit import SPECIALS

INEXACT = {"exp", "expp", "log", "logp", "pow", "sincos", "lit"}


def exact_program(seed, version, size=60):
    g = G._Gen(seed, G.VERSIONS[version], size)
    g.ops = [o for o in g.ops if o not in INEXACT]
    return decode(encode(g.run()))


def random_inputs(prog, rng, n):
    inputs = {}
    for ins in prog.dcls:
        d = ins.dst
        if d.reg_type in (R.D3DSPR_INPUT, R.D3DSPR_TEXTURE):
            a = (rng.standard_normal((n, 4)) * 2).astype(np.float32)
            special = rng.random((n, 4)) < 0.15
            a[special] = rng.choice(SPECIALS, int(special.sum()))
            inputs[(d.reg_type, d.index)] = a
    return inputs


@pytest.mark.parametrize("version", sorted(G.VERSIONS))
@pytest.mark.parametrize("seed", range(8))
def test_generated_programs_match_the_reference(version, seed):
    prog = exact_program(seed, version)
    rng = np.random.default_rng(seed)
    n = 16
    inputs = random_inputs(prog, rng, n)
    misc = None
    if version == "ps_3_0":
        misc = {0: rng.uniform(0, 64, (n, 4)).astype(np.float32),
                1: np.repeat(rng.choice([-1.0, 1.0], (n, 1)), 4, axis=1).astype(np.float32)}
    f = (rng.standard_normal((256, 4)) * 2).astype(np.float32)
    i = rng.integers(-3, 6, (16, 4))
    b = rng.integers(0, 2, 16)
    with float32_rules():
        compare(prog, inputs, n, f=f, i=i, b=b, misc=misc)


def test_the_generator_still_has_the_options_this_test_relies_on():
    # _Gen.ops is the generator's private list of opcode names: if it goes away, say so
    g = G._Gen(0, G.VERSIONS["vs_3_0"], 60)
    assert "exp" in g.ops and "mad" in g.ops
