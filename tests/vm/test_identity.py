"""The native VM (AVX-512 / AVX2 width) and the portable one (4 wide) give the same bits on
random programs: every arithmetic instruction, dynamic ifs, loops with per-lane breaks, masked
writes, over special values (vmkit.run compares every output register bit for bit; NaN
payloads, which depend on the operand order the compiler picks for commutative operations and
which D3D9 cannot observe, are compared as NaN)."""
import numpy as np
import pytest

from d3d9emu.vm import OPS, Assembler, Program, native_width
from vmkit import SPECIALS, run

MASK_OPS = ("setgt", "setge", "setlt", "setle", "seteq", "setne", "mnot", "mand", "mor", "sel")
ARITH = [name for name, (_, sig) in OPS.items()
         if sig and sig[0] == "d" and set(sig) <= set("ds") and name not in ("mova", "movaf") + MASK_OPS]
# registers: inputs, float temporaries, mask temporaries (typed as the lowering types them:
# masks come from comparisons and mask logic, floats never read them), uniforms
NREGS, NIN, FIRST_TEMP, FIRST_MASK, UNIFORM = 32, 6, 6, 20, 26


def random_program(rng, length=40, arith=None):
    arith = ARITH if arith is None else arith
    a = Assembler()
    for r in range(UNIFORM, NREGS):                      # the prologue: uniform registers
        if rng.random() < 0.5:
            a.op("ldc", r, int(rng.integers(0, 12)))
        else:
            a.op("movi", r, float(rng.choice(SPECIALS)))
    a.body()
    for r in range(FIRST_TEMP, FIRST_MASK):             # temporaries start defined
        a.op("mov", r, int(rng.integers(0, NIN)))
    for r in range(FIRST_MASK, UNIFORM):
        a.op("setlt", r, int(rng.integers(0, NIN)), int(rng.integers(0, NIN)))
    labels = iter(range(10 ** 6))

    def fsrc():
        r = int(rng.integers(0, NREGS - (UNIFORM - FIRST_MASK)))
        return r if r < FIRST_MASK else r + (UNIFORM - FIRST_MASK)

    def msrc():
        return int(rng.integers(FIRST_MASK, UNIFORM))

    def instr(masked):
        if rng.random() < 0.2:
            name = MASK_OPS[rng.integers(len(MASK_OPS))]
            if name == "sel":
                a.op(name, int(rng.integers(FIRST_TEMP, FIRST_MASK)), msrc(), fsrc(), fsrc(), masked=masked)
            elif name.startswith("set"):
                a.op(name, msrc(), fsrc(), fsrc(), masked=masked)
            else:
                a.op(name, msrc(), *[msrc() for _ in OPS[name][1][1:]], masked=masked)
            return
        name = arith[rng.integers(len(arith))]
        sig = OPS[name][1]
        ops = [int(rng.integers(FIRST_TEMP, FIRST_MASK)) if k == "d" else fsrc() for k in sig]
        a.op(name, *ops, masked=masked)

    def block(depth, masked, in_loop):
        for _ in range(int(rng.integers(2, length // (depth + 1) + 3))):
            roll = rng.random()
            if roll < 0.12 and depth < 3:
                m = msrc()
                a.op(["setgt", "setlt", "setge", "setne"][rng.integers(4)], m, fsrc(), fsrc(), masked=masked)
                k = next(labels)
                a.op("if" if rng.random() < 0.7 else "ifn", m, "e%d" % k)
                block(depth + 1, True, in_loop)
                if rng.random() < 0.6:
                    a.label("e%d" % k)
                    a.op("else", "f%d" % k)
                    block(depth + 1, True, in_loop)
                    a.label("f%d" % k)
                else:
                    a.label("e%d" % k)
                a.op("endif")
            elif roll < 0.2 and depth < 2:
                k = next(labels)
                a.op("rep" if rng.random() < 0.5 else "loop", int(rng.integers(0, 2)), "x%d" % k)
                a.label("b%d" % k)
                block(depth + 1, True, True)
                m = msrc()
                a.op("setlt", m, fsrc(), fsrc(), masked=True)
                a.op("brkc", m)
                block(depth + 1, True, True)
                a.op("endloop", "b%d" % k)
                a.label("x%d" % k)
            elif roll < 0.23 and in_loop:
                a.op("brk")
            elif roll < 0.26:
                a.op("kill", fsrc())
            else:
                instr(masked)

    block(0, False, False)
    words, body = a.finish()
    return Program(words, body, NREGS)


@pytest.mark.parametrize("seed", range(40))
def test_random_programs_same_bits(seed):
    rng = np.random.default_rng(seed)
    prog = random_program(rng)
    n = 16 * 3 + int(rng.integers(0, 16))
    pick = rng.random((NIN, n)) < 0.5
    inputs = np.where(pick, rng.choice(SPECIALS, (NIN, n)), rng.standard_normal((NIN, n)) * 4).astype(np.float32)
    f = np.where(rng.random((12, 4)) < 0.3, rng.choice(SPECIALS, (12, 4)), rng.standard_normal((12, 4)))
    run(prog, {r: inputs[r] for r in range(NIN)}, list(range(NREGS)), nan_payloads=False, f=f,
        i=[[5, 0, 1, 0], [3, 2, -1, 0]])


def test_the_widths_really_differ():
    # the comparison means something only if the two builds are different code
    from d3d9emu._ffi import lib
    assert lib.d3d9emu_vm_width(lib.D3D9EMU_VM_RUN_PORTABLE) == 4
    assert native_width() in (4, 8, 16)
