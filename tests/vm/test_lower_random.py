"""Random vs_3_0 and ps_3_0 programs (arithmetic with swizzles, masks and modifiers, predication, dynamic
and static ifs, rep/loop with per-lane breaks, aL-relative constants, inputs and outputs,
texkill, calls) must
compute the same bits through the optimised lowering (renaming, hoisting, folding, dead code,
register sharing) as through the plain one (every D3D9 register in its own VM registers, every
instruction per block): the optimisations change where values live, never a value. NaN
payloads are compared as NaN (vmkit)."""
import numpy as np
import pytest

from d3d9emu import D3DXAssembleShader
from d3d9emu._ffi import lib as R
import d3d9emu.shader as S
from d3d9emu.hresult import D3DError
from d3d9emu.vm.lower import lower
from vmkit import SPECIALS, canonical_nans

XYZW = "xyzw"
ARITH2 = ["add", "sub", "mul", "min", "max", "slt", "sge"]
ARITH3 = ["mad", "lrp"]
ARITH1 = ["mov", "frc", "abs"]
SCALAR1 = ["rcp", "rsq", "exp", "log", "expp", "logp"]
CMPS = ["gt", "ge", "lt", "le", "eq", "ne"]


class Gen:
    def __init__(self, rng, exact=False, ps=False):
        self.exact = exact          # only instructions whose results are exactly rounded
        self.ps = ps                # a ps_3_0 program (v[aL] reads, texkill) instead of vs_3_0
        self.rng = rng
        self.lines = []
        self.labels = 0
        self.in_loop = 0

    def pick(self, seq):
        return seq[int(self.rng.integers(len(seq)))]

    def mask(self):
        m = ""
        while not m:
            m = "".join(c for c in XYZW if self.rng.random() < 0.5)
        return "" if m == "xyzw" else "." + m

    def swz(self, replicate=False):
        if replicate:
            return "." + self.pick(XYZW)
        if self.rng.random() < 0.4:
            return ""
        return "." + "".join(self.pick(XYZW) for _ in range(4))

    def src(self, const_ok=True, replicate=False):
        roll = self.rng.random()
        if roll < 0.2 and const_ok:
            if self.in_loop and self.rng.random() < 0.3:
                reg = "c[aL + %d]" % int(self.rng.integers(0, 4))
            else:
                reg = "c%d" % int(self.rng.integers(0, 8))
        elif roll < 0.45:
            if self.ps and self.in_loop and self.rng.random() < 0.3:
                reg = "v[aL + %d]" % int(self.rng.integers(0, 2))
            else:
                reg = "v%d" % int(self.rng.integers(0, 3))
        else:
            reg = "r%d" % int(self.rng.integers(0, 6))
        mod = self.rng.random()
        swz = self.swz(replicate)
        if mod < 0.15:
            return "-" + reg + swz
        if mod < 0.25 and "[" not in reg:
            return reg + "_abs" + swz
        return reg + swz

    def srcs(self, n, replicate=False):
        # one constant register per instruction at most (the read-port rule)
        out, const = [], False
        for _ in range(n):
            s = self.src(const_ok=not const, replicate=replicate)
            const |= "c" in s.split(".")[0] and s.lstrip("-")[0] == "c"
            out.append(s)
        return out

    def dst(self):
        return "r%d" % int(self.rng.integers(0, 6)) + self.mask()

    def pred(self):
        if self.rng.random() < 0.15:
            return "(%sp0.%s) " % ("!" if self.rng.random() < 0.3 else "", self.pick(XYZW))
        return ""

    def emit(self, line):
        self.lines.append(line)

    def arith(self):
        kind = self.rng.random()
        sat = "_sat" if self.rng.random() < 0.1 else ""
        p = self.pred()
        if kind < 0.35:
            op = self.pick(ARITH2[:5] if self.ps else ARITH2)          # ps has no slt, sge
            self.emit("%s%s%s %s, %s" % (p, op, sat, self.dst(), ", ".join(self.srcs(2))))
        elif kind < 0.5:
            op = self.pick(ARITH3)
            self.emit("%s%s%s %s, %s" % (p, op, sat, self.dst(), ", ".join(self.srcs(3))))
        elif kind < 0.62:
            self.emit("%s%s%s %s, %s" % (p, self.pick(ARITH1), sat, self.dst(), self.srcs(1)[0]))
        elif kind < 0.74:
            ops = ["rcp", "rsq"] if self.exact else SCALAR1[:4] if self.ps else SCALAR1
            self.emit("%s%s%s %s, %s" % (p, self.pick(ops), sat, self.dst(), self.srcs(1, True)[0]))
        elif kind < 0.78:
            if self.exact:
                return self.arith()
            self.emit("%spow%s %s, %s" % (p, sat, self.dst(), ", ".join(self.srcs(2, True))))
        elif kind < 0.84:
            self.emit("%s%s%s %s, %s" % (p, self.pick(["dp3", "dp4"]), sat, self.dst(), ", ".join(self.srcs(2))))
        elif kind < 0.87:
            self.emit("%snrm %s, %s" % (p, "r%d" % int(self.rng.integers(0, 6)) + self.pick([".xyz", "", ".xy"]),
                                       "r%d" % int(self.rng.integers(0, 6))))
        elif kind < 0.89:
            d, a, b = self.rng.permutation(6)[:3]
            self.emit("%scrs r%d.xyz, r%d, r%d" % (p, d, a, b))
        elif kind < 0.91:
            if self.exact:
                return self.arith()
            self.emit("%ssincos r%d.xy, %s" % (p, int(self.rng.integers(0, 6)), self.srcs(1, True)[0]))
        elif kind < 0.93:
            d, a = self.rng.permutation(6)[:2]
            op = self.pick(["m4x4", "m3x3"])
            self.emit("%s%s r%d%s, r%d, c%d" % (p, op, d, "" if op == "m4x4" else ".xyz", a,
                                              int(self.rng.integers(0, 4))))
        elif kind < 0.95:
            if self.exact or self.ps:
                return self.arith()
            self.emit("%slit r%d, r%d" % (p, *self.rng.integers(0, 6, 2)))
        elif kind < 0.97:
            if self.ps:
                return self.arith()
            self.emit("%ssgn r%d%s, %s" % (p, int(self.rng.integers(0, 6)), self.mask(), self.srcs(1)[0]))
        else:
            self.emit("setp_%s p0%s, %s" % (self.pick(CMPS), self.mask(), ", ".join(self.srcs(2))))

    def block(self, depth):
        for _ in range(int(self.rng.integers(3, 9))):
            roll = self.rng.random()
            if roll < 0.1 and depth < 3:
                self.emit("if_%s %s, %s" % (self.pick(CMPS), *self.srcs(2, True)))
                self.block(depth + 1)
                if self.rng.random() < 0.5:
                    self.emit("else")
                    self.block(depth + 1)
                self.emit("endif")
            elif roll < 0.15 and depth < 3:
                self.emit(self.pick(["if b0", "if b1", "if p0.x", "if !p0.y"]))
                self.block(depth + 1)
                self.emit("endif")
            elif roll < 0.22 and depth < 2:
                self.emit(self.pick(["rep i0", "loop aL, i1"]))
                loop = self.lines[-1].startswith("loop")
                self.in_loop += loop
                self.block(depth + 1)
                self.emit("break_%s %s, %s" % (self.pick(CMPS), *self.srcs(2, True)))
                if loop and self.rng.random() < 0.5 and not self.ps:
                    self.emit("mov o[aL + 1], r%d" % int(self.rng.integers(0, 6)))
                self.block(depth + 1)
                self.in_loop -= loop
                self.emit("endloop" if loop else "endrep")
            elif roll < 0.25:
                self.emit("call l%d" % int(self.rng.integers(0, 2)))
            elif roll < 0.27:
                self.emit("callnz l1, %s" % self.pick(["b0", "p0.z", "!p0.w"]))
            elif roll < 0.29 and self.ps:
                self.emit("texkill r%d" % int(self.rng.integers(0, 6)))
            else:
                self.arith()


def random_vs(seed, exact=False, ps=False):
    rng = np.random.default_rng(seed)
    g = Gen(rng, exact, ps)
    if ps:
        io = ["ps_3_0", "dcl_texcoord0 v0", "dcl_texcoord1 v1", "dcl_texcoord2 v2"]
    else:
        io = ["vs_3_0", "dcl_position v0", "dcl_texcoord0 v1", "dcl_texcoord1 v2",
              "dcl_position o0", "dcl_texcoord0 o1", "dcl_texcoord1 o2", "dcl_texcoord2 o3"]
    head = io + [
            "defi i0, %d, 0, 0, 0" % int(rng.integers(0, 5)), "defi i1, %d, %d, %d, 0" % (
                int(rng.integers(0, 4)), int(rng.integers(0, 3)), int(rng.integers(-1, 2)))]
    for k in range(4, 8):
        vals = [float(rng.choice(SPECIALS)) if rng.random() < 0.3 else float(np.float32(rng.normal() * 3))
                for _ in range(4)]
        head.append("def c%d, %s" % (k, ", ".join(repr(float(np.float32(v))).replace("inf", "3e38")
                                                   .replace("nan", "0") for v in vals)))
    g.emit("mov r0, v0")
    g.emit("mov r1, v1.yzwx")
    g.emit("setp_gt p0, v2, v1")
    g.block(0)
    if ps:
        g.emit("add r4, r0, r2")
        g.emit("mov oC0, r4")
        g.emit("mov oC1, r1")
        g.emit("mov oDepth, r3.z")
    else:
        g.emit("mov o0, r0")
        g.emit("mov o1, r1")
        g.emit("add o2, r2, r3")
    g.emit("ret")
    for lab in range(2):
        g.emit("label l%d" % lab)
        for _ in range(int(rng.integers(1, 4))):
            g.arith()
        g.emit("ret")
    return "\n".join(head + g.lines) + "\n"


def program_of(src):
    buf, _ = D3DXAssembleShader(src, len(src), None, None, 0)
    return S.load(buf)


def run_both(low, inputs, f, i, b):
    out, kill = low.run(inputs, f=f, i=i, b=b)
    out_p, kill_p = low.run(inputs, f=f, i=i, b=b, portable=True)
    for k in out:
        assert np.array_equal(canonical_nans(out[k]), canonical_nans(out_p[k])), k
    assert np.array_equal(kill, kill_p)
    return out, kill


@pytest.mark.parametrize("ps", [False, True], ids=["vs_3_0", "ps_3_0"])
@pytest.mark.parametrize("seed", range(40))
def test_optimised_lowering_computes_the_plain_lowering_bits(seed, ps):
    src = random_vs(seed, ps=ps)
    try:
        prog = program_of(src)
    except D3DError:
        pytest.skip("generated program not valid vs_3_0")     # counted by the test below
    fast, plain = lower(prog), lower(prog, optimize=False)
    rng = np.random.default_rng(seed + 100)
    n = 37
    inputs = {}
    for j in range(3):
        for c in range(4):
            vals = rng.standard_normal(n) * 3
            special = rng.random(n) < 0.2
            vals[special] = rng.choice(SPECIALS, int(special.sum()))
            inputs[(R.D3DSPR_INPUT, j, c)] = vals.astype(np.float32)
    f = rng.standard_normal((8, 4)).astype(np.float32)
    b = [int(rng.integers(0, 2)), int(rng.integers(0, 2))]
    a, ka = run_both(fast, inputs, f, None, b)
    p, kp = run_both(plain, inputs, f, None, b)
    assert np.array_equal(ka, kp)
    assert set(a) == set(p)
    for k in a:
        assert np.array_equal(canonical_nans(a[k]), canonical_nans(p[k])), (k, src)
    assert fast.body_instructions <= plain.body_instructions


def test_most_generated_programs_are_valid():
    valid = 0
    for seed in range(60):
        for ps in (False, True):
            try:
                program_of(random_vs(seed, ps=ps))
                valid += 1
            except D3DError:
                pass
    assert valid >= 110, valid
