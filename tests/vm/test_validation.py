"""The VM's validator: every malformed program is refused with a message naming the broken rule
(d3d9emu_vm_new), and no program it accepts - however hostile - reads or writes outside the
register file or the constants (tools/sanitize.sh runs these under ASan/UBSan)."""
import numpy as np
import pytest

from d3d9emu.vm import OPS, Assembler, Program, VMError, assemble
from vmkit import assert_equal_f32, run


def refused(text, match, nregs=None, body=None):
    if isinstance(text, str):
        words, b, used = assemble(text)
        nregs = nregs if nregs is not None else max(used, 1)
        body = b if body is None else body
    else:
        words = np.array(text, dtype=np.uint32)
    with pytest.raises(VMError, match=match):
        Program(words, body or 0, nregs)


def test_opcode_table_comes_from_c():
    names = list(OPS)
    assert len(names) == len(set(names))
    assert sorted(n for n, _ in OPS.values()) == list(range(len(OPS)))
    for name, (_number, sig) in OPS.items():
        assert name and set(sig) <= set("dsfkibnot"), name


@pytest.mark.parametrize("text,match", [
    (".body\n if r0, x\n x: end", "block not closed"),
    (".body\n endif\n end", "endif without an open if"),
    (".body\n else x\n x: endif\n end", "else without an open if"),
    (".body\n endloop 0\n end", "endloop without an open loop"),
    (".body\n brk\n end", "brk outside a loop"),
    (".body\n ldcl r0, 0, 0\n end", "reads aL outside a loop"),
    (".body\n rep i0, e\n b: ldcl r0, 0, 0\n endloop b\n e: end", "reads aL outside a loop"),
    (".body\n ldcl r0, 0, 4\n end", "component 4 is not 0-3"),
    (".body\n loop i0, e\n b: rld r0, 1, 2, 0\n endloop b\n e: end", "outside the register file"),
    (".body\n loop i0, e\n b: rst 1, 0, 0, r0\n endloop b\n e: end", "empty register array"),
    (" kill r0\n.body\n end", "kill is not allowed in the prologue"),
    (" add.m r0, r0, r0\n.body\n end", "masked instruction in the prologue"),
    (".body\n kill.m r0\n end", "kill cannot be masked"),
    (".body\n x: jmp x\n end", "not a later instruction"),
    (".body\n jmp 99\n end", "not a later instruction"),
    (".body\n movi r0, 1.0\n if r0, x\n jmp y\n x: endif\n y: end", "jumps into or out of a block"),
    (".body\n movi r0, 1.0\n jmp x\n if r0, x\n x: endif\n end", "jumps into or out of a block"),
    (".body\n movi r0, 1.0\n if r0, x\n jmp x\n movi r0, 2.0\n x: else y\n y: endif\n end", None),
    (".body\n movi r0, 1.0\n if r0, y\n x: else y\n y: endif\n end", "is not its else"),
    (".body\n movi r0, 1.0\n if r0, x\n x: else x\n endif\n end", "is not its endif"),
    (".body\n loop i0, e\n b: endloop 0\n e: end", "is not its loop's body"),
    (".body\n loop i0, 0\n b: endloop b\n end", "is not after its endloop"),
])
def test_malformed_programs(text, match):
    if match is None:
        words, body, used = assemble(text)          # a jump to the else that closes its region: fine
        Program(words, body, used)
    else:
        refused(text, match)


def test_registers_outside_the_file():
    refused(".body\n add r0, r1, r9\n end", "register 9 is outside the register file", nregs=4)
    refused(".body\n sincos r0, r4, r1\n end", "register 4 is outside", nregs=4)


def test_encoding_errors():
    add = OPS["add"][0]
    refused([0xFFFF], "unknown opcode word")
    refused([add, 0, 0], "operands run past the end")
    refused([OPS["end"][0] | 0x1000], "unknown opcode word")
    refused([OPS["movi"][0], 0, 0], "does not end with end", nregs=1)
    refused([OPS["end"][0], OPS["end"][0], OPS["end"][0]], "end before the end of the program", nregs=1)
    with pytest.raises(VMError, match="registers"):
        Program(np.array([OPS["end"][0]], np.uint32), 0, 0)
    with pytest.raises(VMError, match="registers"):
        Program(np.array([OPS["end"][0]], np.uint32), 0, 100000)
    with pytest.raises(VMError, match="past the program"):
        Program(np.array([OPS["end"][0]], np.uint32), 5, 1)
    # an instruction may not straddle the prologue's end
    a = Assembler()
    a.op("movi", 0, 1.0)
    words = np.array(a.words + [OPS["end"][0]], np.uint32)
    with pytest.raises(VMError, match="past the end of the prologue"):
        Program(words, 2, 1)


def test_depth_limits():
    deep_if = ".body\n movi r0, 1.0\n" + "".join(" if r0, e%d\n" % k for k in range(33)) + \
        "".join(" e%d: endif\n" % k for k in reversed(range(33))) + " end"
    refused(deep_if, "nested deeper than 32")
    deep_loop = ".body\n" + "".join(" rep i0, e%d\n b%d:\n" % (k, k) for k in range(9)) + \
        "".join(" endloop b%d\n e%d:\n" % (k, k) for k in reversed(range(9))) + " end"
    refused(deep_loop, "nested deeper than 8")


def test_hostile_values_stay_inside_the_buffers():
    # constant indices far outside, a0 from huge values and NaN, aL beyond every array: all
    # read 0 (R20) and write nothing, never outside memory (checked again under ASan)
    prog = """
    .body
        ldc r1, 4000000000
        mova r2, r0
        ldcr r3, r2, 4294967295, 3
        ldcr r4, r2, 2147483647, 0
        movi r5, 0.0
        loop i0, after
    body:
        ldcl r6, 4294967295, 2
        add r5, r5, r6
        rld r7, 8, 2, 2147483647
        rst 8, 2, -2147483648, r0
        endloop body
    after:
        end
    """
    x = np.array([0, 1e38, -1e38, np.nan, np.inf, -np.inf, 2147483647.0, -2147483648.0], np.float32)
    out, _ = run(prog, {0: x}, [1, 3, 4, 5, 7], f=np.ones((4, 4)), i=[[255, 255, 127, 0]], nregs=16)
    assert not out.any()


def test_huge_loop_nests_finish():
    # four nested loops of 255 iterations would be 4e9 body runs; three (16.6 M) run in a
    # moment on one block, and the counts are clamped, so no constant makes it unbounded
    prog = ".body\n movi r0, 0.0\n movi r1, 1.0\n" + "".join(" rep i0, e%d\n b%d:\n" % (k, k) for k in range(3)) + \
        " add r0, r0, r1\n" + "".join(" endloop b%d\n e%d:\n" % (k, k) for k in reversed(range(3))) + " end"
    out, _ = run(prog, outputs=[0], i=[[1 << 30, 0, 0, 0]], n=1)
    assert out[0, 0] == 255.0 ** 3


def test_random_words_never_crash():
    # seeded fuzz: random word streams (some of them valid), run when accepted
    rng = np.random.default_rng(12)
    names = list(OPS)
    accepted = 0
    for trial in range(3000):
        n = int(rng.integers(1, 24))
        words = []
        for _ in range(n):
            name = names[rng.integers(len(names))]
            number, sig = OPS[name]
            words.append(number | (0x100 if rng.random() < 0.1 else 0))
            for kind in sig:
                words.append(int(rng.integers(0, 6)) if rng.random() < 0.9 else int(rng.integers(0, 1 << 32)))
        if rng.random() < 0.7:
            words.append(OPS["end"][0])
        words = np.array(words, dtype=np.uint32)
        body = int(rng.integers(0, len(words))) if rng.random() < 0.3 else 0
        try:
            p = Program(words, body, int(rng.integers(1, 8)))
        except VMError:
            continue
        accepted += 1
        p.run({0: rng.standard_normal(20)}, [0], f=rng.standard_normal((3, 4)), i=[[3, 1, 1, 0]], b=[1, 0])
    assert accepted > 20


def test_run_checks_its_register_lists():
    p = Program.from_text(".body\n mov r1, r0\n end")
    with pytest.raises(VMError, match="outside the program's 2 registers"):
        p.run({5: [1.0]}, [1])
    with pytest.raises(VMError, match="outside"):
        p.run({0: [1.0]}, [2])
    out, _ = p.run({0: [3.0]}, [1])
    assert_equal_f32(out[0], [3.0])
