"""The VM's bits are fixed across machines and builds, not only between the two instantiations of
one build: a digest of outputs on fixed programs and inputs (the transcendental sweeps, the
Phong pixel shader of bench/vm_shaders.py, random programs) must match the recorded one on every
machine - AVX-512, AVX2 or plain SSE2 (D3D9EMU_PORTABLE=1) - and every compiler.

A deliberate change of the VM's arithmetic (a new polynomial, a rule change) changes the
digest: record the new one with the change and say why in the commit."""
import hashlib
import os
import sys

import numpy as np

from d3d9emu.vm import Program
from test_identity import NIN, NREGS, random_program
from vmkit import SPECIALS, canonical_nans, op

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
from vm_shaders import CONSTANTS, INPUTS, OUTPUTS, PHONG_PS  # noqa: E402

DIGEST = "aa629089abc2372be17f05feba02fc64f4acf2b97312b39a88cba9215d6df16a"
# the instructions the random programs draw from, fixed so that adding one to the VM does not
# change the programs (and the digest)
ARITH = ("mov", "neg", "abs", "add", "sub", "mul", "mad", "dp2", "dp2add", "dp3", "dp4", "min", "max", "slt",
         "sge", "sgn", "cmp", "cnd", "sat", "lrp", "frc", "flr", "rcp", "rsq", "exp", "log", "pow", "nrm3",
         "nrmf", "crs", "sincos", "lit")


def outputs():
    grid = np.linspace(-200, 200, 4001).astype(np.float32)
    yield op("exp", grid)
    yield op("log", np.exp2(grid / 2).astype(np.float32))
    yield op("pow", np.abs(grid) / 50, grid / 40)
    yield from op("sincos", grid / 20, nout=2)
    yield from op("nrm3", grid, grid[::-1], grid / 3, nout=3)
    rng = np.random.default_rng(2024)
    n = 4096
    vin = {r: rng.standard_normal(n).astype(np.float32) for r in INPUTS}
    yield Program.from_text(PHONG_PS).run(vin, OUTPUTS, f=CONSTANTS)[0]
    for seed in range(12):
        rng = np.random.default_rng(1000 + seed)
        prog = random_program(rng, arith=ARITH)
        x = np.where(rng.random((NIN, 77)) < 0.5, rng.choice(SPECIALS, (NIN, 77)),
                     rng.standard_normal((NIN, 77)) * 4).astype(np.float32)
        out, kill = prog.run({r: x[r] for r in range(NIN)}, list(range(NREGS)), f=rng.standard_normal((12, 4)),
                             i=[[5, 0, 1, 0], [3, 2, -1, 0]])
        yield out
        yield kill.astype(np.float32)


def digest():
    h = hashlib.sha256()
    for a in outputs():
        h.update(canonical_nans(np.asarray(a, dtype=np.float32)).tobytes())
    return h.hexdigest()


def test_digest_is_the_recorded_one():
    assert digest() == DIGEST


if __name__ == "__main__":
    print(digest())
