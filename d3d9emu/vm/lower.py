"""Lowering: a validated D3D9 shader (the d3d9emu.shader model) to a VM program.

``lower(program)`` returns a :class:`Lowered`: the VM program and what a pipeline stage needs to
run it - which VM register holds each input and output component it reads or writes, which
constants it reads, the shader's own def/defi/defb values.

The steps, in order:

1. **Inlining.** ``call``/``callnz`` bodies are copied in (D3D9 forbids recursion and nests calls
   at most 4 deep); ``callnz`` becomes an if. A program larger than ``MAX_INSTRUCTIONS`` after
   inlining is refused. Inlining keeps the VM free of a call stack per block and lets hoisting
   and register allocation see through calls.
2. **Scalarisation.** Every D3D9 register component is a value; swizzles pick components,
   source modifiers become instructions (R17), result shifts and ``_sat`` too (R18, R11), write
   masks choose which components are computed. Outside flow-control blocks every write makes a
   new value (so ``mov r0, c0`` costs nothing, and reads of a register being written by the same
   instruction see the old value); inside a block, D3D9 registers live in fixed "home" values,
   written with the execution mask where the lanes can diverge.
3. **Flow control.** ``if b#``, ``callnz b#`` and comparisons of constants are uniform: jumps.
   ``if p0``, ``ifc``, ``breakc``, ``breakp`` are per lane: execution masks (R22). ``rep`` and
   ``loop`` read their counts from the int constants at run time (R21).
4. **Uniform prologue.** Constant loads, literals and every instruction whose operands are all
   uniform (constants, literals, results of such instructions) move to the prologue, run once
   per draw.
5. **Peephole, liveness, dead code, allocation.** Moves into home values are folded into the
   instruction that computes the value; dead instructions are removed; temporaries that may be
   read before any write are set to 0 at the start of each block (R25); values are packed into
   as few VM registers as their live ranges allow.
"""
from dataclasses import dataclass, field, replace
from typing import Dict, Tuple

import numpy as np

from .._ffi import lib as R
from ..hresult import D3DError
from . import OPS, Assembler, Program

MAX_INSTRUCTIONS = 200000       # VM instructions after inlining and scalarisation
MAX_EXECUTED = R.D3D9EMU_VM_MAX_EXECUTED   # R27: D3D9 instructions one lane may execute

PURE_EXCLUDED = {"kill", "rst", "if", "ifn", "else", "endif", "loop", "rep", "endloop", "brk", "brkc",
                 "jmp", "jmz", "end", "nop", "label", "budget"}
NOT_HOISTABLE = {"ldcl", "rld"}          # read aL: not uniform
CMP_OPS = {R.D3DSPC_GT: "setgt", R.D3DSPC_EQ: "seteq", R.D3DSPC_GE: "setge", R.D3DSPC_LT: "setlt",
           R.D3DSPC_NE: "setne", R.D3DSPC_LE: "setle"}
CONST_TYPES = (R.D3DSPR_CONST, R.D3DSPR_CONST2, R.D3DSPR_CONST3, R.D3DSPR_CONST4)


def _err(message, ins=None):
    where = "" if ins is None else "token %d (%s): " % (ins.offset, ins.name)
    return D3DError(R.D3DERR_INVALIDCALL, "shader: %s%s" % (where, message))


@dataclass
class VIns:
    op: str
    args: list
    masked: bool = False

    def regs(self, kind):
        sig = OPS[self.op][1] if self.op != "label" else ""
        return [a for k, a in zip(sig, self.args) if k == kind]


@dataclass
class Lowered:
    """A shader lowered to the VM.

    ``inputs`` / ``outputs``: (reg_type, index, component) -> VM register, for the components the
    program reads / writes (D3D9 register types: D3DSPR_INPUT v#, D3DSPR_TEXTURE t# and
    D3DSPR_MISCTYPE vPos/vFace in pixel shaders; D3DSPR_RASTOUT oPos/oFog/oPts, D3DSPR_ATTROUT
    oD#, D3DSPR_TEXCRDOUT oT#/o#, D3DSPR_COLOROUT oC#, D3DSPR_DEPTHOUT oDepth). An output
    component some lanes may leave unwritten holds its stage default there (``output_default``);
    for a vs_1_x / vs_2_x oPts that is the point size, so ``inputs`` then lists
    (D3DSPR_RASTOUT, D3DSRO_POINT_SIZE, 0) too: the stage puts the render state's point size in
    that register. A component missing from ``outputs`` is never written: the stage supplies
    its default itself. ``float_consts``:
    the c registers read directly; ``relative_consts``: whether the program indexes the float
    constants at run time (then the whole array must be supplied); ``defs`` / ``defis`` /
    ``defbs``: the shader's own constants, which replace the device's in the arrays the VM reads
    (``uniforms``). ``kills``: the program may discard pixels."""
    program: Program
    version: object
    inputs: Dict[Tuple[int, int, int], int]
    outputs: Dict[Tuple[int, int, int], int]
    float_consts: tuple
    relative_consts: bool
    int_consts: tuple
    bool_consts: tuple
    defs: dict
    defis: dict
    defbs: dict
    kills: bool
    input_semantics: dict = field(default_factory=dict)
    output_semantics: dict = field(default_factory=dict)
    prologue_instructions: int = 0
    body_instructions: int = 0
    counts: bool = False              # R27: the program counts executed instructions (budget)
    count_tree: list = field(default_factory=list)
    counted: "Lowered" = None         # the counting variant, when int constants decide

    def for_constants(self, i=None):
        """The variant a draw with these int constants runs (R27): this one, or ``counted``
        when its loops could pass the instruction budget. i: the device's int registers."""
        if self.counted is None:
            return self
        _, ia, _ = self.uniforms(None, i, None)
        return self.counted if executed_bound(self.count_tree, ia) > MAX_EXECUTED else self

    def uniforms(self, f=None, i=None, b=None):
        """The constant arrays the VM reads for one draw: the device's (any length; missing
        registers are 0) with the shader's def/defi/defb values in place."""
        nf = max([len(f) if f is not None else 0] + [k + 1 for k in self.defs] + [k + 1 for k in self.float_consts])
        fa = np.zeros((nf, 4), np.float32)
        if f is not None and len(f):
            fa[:len(f)] = np.asarray(f, np.float32).reshape(-1, 4)
        for k, v in self.defs.items():
            fa[k] = v
        ni = max([len(i) if i is not None else 0] + [k + 1 for k in self.defis] + [k + 1 for k in self.int_consts])
        ia = np.zeros((ni, 4), np.int32)
        if i is not None and len(i):
            ia[:len(i)] = np.asarray(i, np.int32).reshape(-1, 4)
        for k, v in self.defis.items():
            ia[k] = v
        nb = max([len(b) if b is not None else 0] + [k + 1 for k in self.defbs] + [k + 1 for k in self.bool_consts])
        ba = np.zeros(nb, np.uint32)
        if b is not None and len(b):
            ba[:len(b)] = np.asarray(b, np.uint32)
        for k, v in self.defbs.items():
            ba[k] = 1 if v else 0
        return fa, ia, ba

    def run(self, inputs, f=None, i=None, b=None, n=None, portable=False):
        """Run over lanes: inputs {(reg_type, index, comp): array}; returns ({output key:
        float32 array}, kill flags). Inputs the program does not read are ignored."""
        low = self.for_constants(i)
        if low is not self:
            return low.run(inputs, f, i, b, n, portable)
        items = [(self.inputs[k], v) for k, v in inputs.items() if k in self.inputs]
        if n is None:
            lens = [len(np.atleast_1d(v)) for v in inputs.values()]
            n = max(lens) if lens else 16
        keys = sorted(self.outputs)
        fa, ia, ba = self.uniforms(f, i, b)
        out, kill = self.program.run(items, [self.outputs[k] for k in keys], n=n, f=fa, i=ia, b=ba,
                                     portable=portable)
        return {k: out[j] for j, k in enumerate(keys)}, kill


class _Lowerer:
    def __init__(self, program, optimize=True, budget=None):
        self.optimize = optimize
        self.force_budget = budget
        self.budget = False
        self.open_count = None            # the budget instruction of the current group (R27)
        self.effect = False               # an output write or kill since it opened
        self.p = program
        self.v = program.version
        self.nvreg = 0
        self.pro = []                 # prologue VIns
        self.code = []                # body VIns
        self.uniform = set()          # vregs defined in the prologue
        self.written = set()          # vregs written at least once (not fresh any more)
        self.home = {}                # D3D9 key -> home vreg
        self.cur = {}                 # D3D9 key -> current vreg (top level renames)
        self.inputs = {}              # D3D9 input key -> input vreg
        self.kind = {}                # vreg -> "input", "home", "tmp"
        self.cache = {}
        self.blocks = []              # open blocks: dicts with kind and masked
        self.labels = 0
        self.float_consts, self.int_consts, self.bool_consts = set(), set(), set()
        self.relative_consts = False
        self.kills = False
        self.pinned_in = None         # ps_3_0 input array: list of 40 vregs (v0.x .. v9.w)
        self.pinned_out = None        # vs_3_0 output array
        self.defs = {ins.dst.index: tuple(float(x) for x in ins.values) for ins in program.defs
                     if ins.opcode == R.D3DSIO_DEF}
        self.def_bits = {ins.dst.index: tuple(ins.raw_values) for ins in program.defs if ins.opcode == R.D3DSIO_DEF}
        self.defis = {ins.dst.index: tuple(int(x) for x in ins.values) for ins in program.defs
                      if ins.opcode == R.D3DSIO_DEFI}
        self.defbs = {ins.dst.index: bool(ins.values[0]) for ins in program.defs if ins.opcode == R.D3DSIO_DEFB}

    # ---- values ----

    def new(self, kind="tmp"):
        self.nvreg += 1
        self.kind[self.nvreg] = kind
        return self.nvreg

    def is_vs(self):
        return self.v.is_vs

    def key_kind(self, rt):
        """How a D3D9 register type is stored: input (read-only, given per block) or home."""
        if rt == R.D3DSPR_INPUT or rt == R.D3DSPR_MISCTYPE:
            return "input"
        if rt == R.D3DSPR_TEXTURE and not self.is_vs():
            return "input"
        return "home"

    def input_vreg(self, key):
        if key not in self.inputs:
            if self.pinned_in is not None and key[0] == R.D3DSPR_INPUT:
                self.inputs[key] = self.pinned_in[4 * key[1] + key[2]]
            else:
                self.inputs[key] = self.new("input")
        return self.inputs[key]

    def home_vreg(self, key):
        if key not in self.home:
            if self.pinned_out is not None and key[0] == R.D3DSPR_OUTPUT and self.is_vs():
                self.home[key] = self.pinned_out[4 * key[1] + key[2]]
            else:
                self.home[key] = self.new("home")
        return self.home[key]

    def get(self, key):
        """The current value of a D3D9 register component."""
        if key in self.cur:
            return self.cur[key]
        if self.key_kind(key[0]) == "input":
            return self.input_vreg(key)
        return self.home_vreg(key)

    def lit(self, x):
        bits = int(np.float32(x).view(np.uint32))
        k = ("lit", bits)
        if k not in self.cache:
            r = self.new()
            self.pro.append(VIns("movi", [r, float(np.float32(x))]))
            self.uniform.add(r)
            self.written.add(r)
            self.cache[k] = r
        return self.cache[k]

    def lit_bits(self, bits):
        k = ("lit", bits)
        if k not in self.cache:
            r = self.new()
            self.pro.append(VIns("movi", [r, float(np.uint32(bits).view(np.float32))]))
            self.uniform.add(r)
            self.written.add(r)
            self.cache[k] = r
        return self.cache[k]

    def const(self, index, comp):
        if index in self.def_bits:
            return self.ps1_clamp(self.lit_bits(self.def_bits[index][comp]))
        k = ("c", index, comp)
        if k not in self.cache:
            r = self.new()
            self.pro.append(VIns("ldc", [r, 4 * index + comp]))
            self.uniform.add(r)
            self.written.add(r)
            self.cache[k] = self.ps1_clamp(r)
            self.float_consts.add(index)
        return self.cache[k]

    def uniform_op(self, op, *srcs):
        """An instruction on uniform values, always in the prologue: its result is cached and
        reused anywhere, so it must not be computed inside a block that may not run."""
        r = self.new()
        self.pro.append(VIns(op, [r, *srcs]))
        self.uniform.add(r)
        self.written.add(r)
        return r

    def ps1_clamp(self, r):
        """R26: ps_1_x reads float constants clamped to [-1, 1]."""
        if not (self.v.is_ps and self.v.major == 1):
            return r
        return self.uniform_op("min", self.uniform_op("max", r, self.lit(-1.0)), self.lit(1.0))

    def bool_mask(self, index, negate=False):
        k = ("b", index, negate)
        if k not in self.cache:
            r = self.new()
            self.pro.append(VIns("ldb", [r, index]))
            self.uniform.add(r)
            self.written.add(r)
            self.bool_consts.add(index)
            if negate:
                r = self.uniform_op("mnot", r)
            self.cache[k] = r
        return self.cache[k]

    # ---- emission ----

    def emit(self, op, *srcs, dsts=1, imm=(), masked=False, into=None):
        """Emit op with fresh destinations (or into the given ones); the operands follow the
        op's signature with the d's first. Returns the destination (or the list of them)."""
        sig = OPS[op][1]
        nd = sig.count("d")
        outs = list(into) if into is not None else [self.new() for _ in range(nd)]
        args, si, di, ii = [], 0, 0, 0
        for k in sig:
            if k == "d":
                args.append(outs[di])
                di += 1
            elif k == "s":
                args.append(srcs[si])
                si += 1
            else:
                args.append(imm[ii])
                ii += 1
        pure = op not in PURE_EXCLUDED and op not in NOT_HOISTABLE
        fresh = all(d not in self.written and self.kind[d] == "tmp" for d in outs)
        ins = VIns(op, args, masked)
        if self.optimize and pure and fresh and not masked and all(s in self.uniform for s in srcs):
            self.pro.append(ins)
            self.uniform.update(outs)
        else:
            self.code.append(ins)
        self.written.update(outs)
        if len(self.code) > MAX_INSTRUCTIONS:
            raise _err("more than %d VM instructions after inlining calls" % MAX_INSTRUCTIONS)
        return outs[0] if nd == 1 else outs

    def control(self, op, *args):
        self.code.append(VIns(op, list(args)))

    def label(self):
        self.labels += 1
        return "L%d" % self.labels

    def place(self, name):
        self.code.append(VIns("label", [name]))

    @property
    def top(self):
        return not self.blocks

    @property
    def masked(self):
        return any(b["masked"] for b in self.blocks)

    def enter_block(self, kind, masked):
        if self.top:
            # values renamed at the top level go to their homes: inside blocks D3D9 registers
            # live in fixed values. The copies are parallel: a source that is itself a home about
            # to be overwritten is saved first.
            moves = [(self.home_vreg(key), v) for key, v in self.cur.items()]
            moves = [(h, v) for h, v in moves if h != v]
            targets = {h for h, _ in moves}
            saved = {}
            for _h, v in moves:
                if v in targets and v not in saved:
                    t = self.new()
                    self.code.append(VIns("mov", [t, v]))
                    saved[v] = t
            for h, v in moves:
                self.code.append(VIns("mov", [h, saved.get(v, v)]))
                self.written.add(h)
            self.cur.clear()
        self.blocks.append({"kind": kind, "masked": masked})

    def leave_block(self):
        self.blocks.pop()

    # ---- operands ----

    def src_value(self, src, comp, ins, cache):
        """Component comp (0..3 of the destination) of a source operand."""
        c = src.swizzle[comp]
        base = self.reg_value(src, c, ins)
        return self.modify(base, src.modifier, ins, cache)

    def reg_value(self, src, c, ins):
        rt = src.reg_type
        if rt in CONST_TYPES:
            if src.rel is None:
                return self.const(src.index, c)
            self.relative_consts = True
            if src.rel.is_loop:
                return self.emit("ldcl", imm=(src.index, c))
            a0 = self.get((R.D3DSPR_ADDR, 0, src.rel.component))
            return self.emit("ldcr", a0, imm=(src.index, c))
        if rt == R.D3DSPR_INPUT and src.rel is not None:
            # ps_3_0 v[aL + n]: the inputs are one register array
            self.need_input_array(ins)
            return self.emit("rld", imm=(("in", c), 10, src.index))
        if rt in (R.D3DSPR_CONSTINT, R.D3DSPR_CONSTBOOL, R.D3DSPR_LOOP, R.D3DSPR_SAMPLER, R.D3DSPR_LABEL):
            raise _err("register type %d cannot be read as a value here" % rt, ins)
        if rt == R.D3DSPR_TEMPFLOAT16:
            raise _err("half-precision temporaries are not supported", ins)
        return self.get((rt, src.index, c))

    def modify(self, x, mod, ins, cache):
        if mod == R.D3DSPSM_NONE:
            return x
        key = (x, mod)
        if key in cache:
            return cache[key]
        if mod == R.D3DSPSM_NEG:
            r = self.emit("neg", x)
        elif mod == R.D3DSPSM_ABS:
            r = self.emit("abs", x)
        elif mod == R.D3DSPSM_ABSNEG:
            r = self.emit("neg", self.emit("abs", x))
        elif mod == R.D3DSPSM_BIAS:
            r = self.emit("sub", x, self.lit(0.5))
        elif mod == R.D3DSPSM_BIASNEG:
            r = self.emit("neg", self.emit("sub", x, self.lit(0.5)))
        elif mod == R.D3DSPSM_SIGN:
            r = self.emit("mad", x, self.lit(2.0), self.lit(-1.0))
        elif mod == R.D3DSPSM_SIGNNEG:
            r = self.emit("neg", self.emit("mad", x, self.lit(2.0), self.lit(-1.0)))
        elif mod == R.D3DSPSM_COMP:
            r = self.emit("sub", self.lit(1.0), x)
        elif mod == R.D3DSPSM_X2:
            r = self.emit("add", x, x)
        elif mod == R.D3DSPSM_X2NEG:
            r = self.emit("neg", self.emit("add", x, x))
        elif mod == R.D3DSPSM_NOT:
            r = self.emit("mnot", x)
        else:
            raise _err("source modifier 0x%08x (texture projection) is not supported" % mod, ins)
        cache[key] = r
        return r

    def need_input_array(self, ins):
        if self.pinned_in is None:
            self.pinned_in = [self.new("input") for _ in range(40)]
            for j in range(10):
                for c in range(4):
                    self.inputs[(R.D3DSPR_INPUT, j, c)] = self.pinned_in[4 * j + c]

    def need_output_array(self, ins):
        if self.pinned_out is None:
            self.pinned_out = [self.new("home") for _ in range(48)]
            for j in range(12):
                for c in range(4):
                    self.home[(R.D3DSPR_OUTPUT, j, c)] = self.pinned_out[4 * j + c]

    # ---- destinations ----

    def assign(self, dst, c, v, ins, predicate=None, cache=None):
        """Write value v to component c of a destination (shift, saturate, predicate, mask)."""
        if dst.shift:
            v = self.emit("mul", v, self.lit(2.0 ** dst.shift))
        if dst.saturate:
            v = self.emit("sat", v)
        if dst.rel is not None:
            # vs_3_0 o[aL + n]
            self.need_output_array(ins)
            if predicate is not None:
                raise _err("a predicated write through aL is not supported", ins)
            self.code.append(VIns("rst", [("out", c), 12, dst.index, v], self.masked or self.budget))
            self.effect = True
            return
        key = (dst.reg_type, dst.index, c)
        if self.key_kind(dst.reg_type) == "input" and dst.reg_type != R.D3DSPR_TEXTURE:
            raise _err("input registers are read-only", ins)
        if predicate is not None:
            p = self.get((R.D3DSPR_PREDICATE, 0, predicate.swizzle[c]))
            old = self.get(key)
            if predicate.modifier == R.D3DSPSM_NOT:
                v = self.emit("sel", p, old, v)
            else:
                v = self.emit("sel", p, v, old)
        pinned = (self.pinned_out is not None and key[0] == R.D3DSPR_OUTPUT and self.is_vs())
        # R27: a lane the budget stops keeps the outputs it wrote, so in a counting program
        # outputs are written with the execution mask (the other registers die with the lane)
        kept = self.budget and (_is_output(self.v, key[0]) or (
            self.v.is_ps and self.v.major == 1 and key[:2] == (R.D3DSPR_TEMP, 0)))
        if self.top and not pinned and self.optimize and not kept:
            self.cur[key] = v
            return
        h = self.home_vreg(key)
        self.code.append(VIns("mov", [h, v], self.masked or kept))
        self.effect = self.effect or kept
        self.written.add(h)

    # ---- instructions ----

    def lower(self):
        from ..shader.opcodes import lookup
        for ins in self.p.instructions:
            info = lookup(ins.opcode, self.v)
            if (info is not None and info.samples) or (ins.opcode == R.D3DSIO_DCL and ins.dst.reg_type == R.D3DSPR_SAMPLER):
                raise _err("texture sampling is not supported yet (textures are a later milestone)", ins)
        items = self.inline()
        self.prescan_loops(items)
        # relative addressing of inputs (ps_3_0 v[aL]) or outputs (vs_3_0 o[aL]): those
        # registers become fixed arrays, set up before any direct access
        for item in items:
            if item[0] != "ins":
                continue
            ins = item[1]
            if any(s.reg_type == R.D3DSPR_INPUT and s.rel is not None for s in ins.srcs):
                self.need_input_array(ins)
            if ins.dst is not None and ins.dst.rel is not None and self.is_vs():
                self.need_output_array(ins)
        self.tree = self.count_tree(items)
        if self.force_budget is None:
            # counted whatever the device's int constants are (0 for the loops they set)? Else
            # lower() makes a counted variant when they could make it pass the budget
            self.budget = executed_bound(self.tree, self.defis, unknown=0) > MAX_EXECUTED
        else:
            self.budget = self.force_budget
        n = 0
        while n < len(items):
            item = items[n]
            self.item_n = n
            if item[0] == "ins":
                group = [item[1]]
                while n + 1 < len(items) and items[n + 1][0] == "ins" and items[n + 1][1].coissue:
                    n += 1
                    group.append(items[n][1])
                self.instruction_group(group)
            elif item[0] == "tick":
                self.count()
            else:
                self.close_count()
                self.flow(item)
            n += 1
        return self.finish()

    def count(self):
        """R27: the executing lanes run one more D3D9 instruction (only in budget mode).

        Counts are added in groups: one ``budget n`` before a run of n D3D9 instructions that
        ends at the first one with an effect a stopped lane must not have (an output write, a
        kill) or at flow control. A lane whose count passes the budget inside a group stops at
        its start instead of partway - the same outputs, since nothing it could observe happens
        before the group's end - and every loop pass has a group, so no lane runs on."""
        if not self.budget:
            return
        if self.open_count is None:
            self.open_count = VIns("budget", [0])
            self.code.append(self.open_count)
        self.open_count.args[0] += 1

    def close_count(self):
        self.open_count = None

    def count_tree(self, items):
        """What one lane can execute at most (R27) as a tree for ``executed_bound``: a list of
        instruction counts and ("loop", int register, subtree) for a rep/loop (both sides of
        every if counted)."""
        root = []
        stack = [root]
        n = 0
        while n < len(items):
            item = items[n]
            cur = stack[-1]
            if item[0] == "tick":
                cur.append(1)
            elif item[0] == "ins":
                ins = item[1]
                op = ins.opcode
                if op in (R.D3DSIO_LOOP, R.D3DSIO_REP):
                    ireg = ins.srcs[1] if op == R.D3DSIO_LOOP else ins.srcs[0]
                    sub = []
                    cur.append(("loop", ireg.index, sub))
                    stack.append(sub)
                elif op in (R.D3DSIO_ENDLOOP, R.D3DSIO_ENDREP):
                    stack.pop()
                elif op not in (R.D3DSIO_ELSE, R.D3DSIO_ENDIF):
                    cur.append(1)
                    while n + 1 < len(items) and items[n + 1][0] == "ins" and items[n + 1][1].coissue:
                        n += 1                           # a co-issued pair counts one
            n += 1
        return _compact(root)

    def inline(self):
        """The main program with every call expanded, as a list of items: ("ins", Instruction)
        (flow-control instructions included), ("if_cond", src, ins) and ("endif",) around the
        body of a callnz, ("tick",) where a call or a subroutine's ret counts for R27."""
        code = [i for i in self.p.instructions if not i.is_declaration]
        labels = {}
        main_end = len(code)
        for n, ins in enumerate(code):
            if ins.opcode == R.D3DSIO_LABEL:
                labels[ins.srcs[0].index] = n
                main_end = min(main_end, n)
        out = []

        def expand(start, stop_at_ret, depth):
            n = start
            while n < len(code):
                ins = code[n]
                op = ins.opcode
                if op == R.D3DSIO_LABEL:
                    return
                if op == R.D3DSIO_RET:
                    if stop_at_ret:
                        out.append(("tick",))        # R27: a subroutine's ret counts one
                    return
                if op in (R.D3DSIO_CALL, R.D3DSIO_CALLNZ):
                    if depth > 8:
                        raise _err("calls nested deeper than the validator allows", ins)
                    target = labels.get(ins.srcs[0].index)
                    if target is None:
                        raise _err("call to an undefined label", ins)
                    out.append(("tick",))            # R27: the call counts one
                    if op == R.D3DSIO_CALLNZ:
                        out.append(("if_cond", ins.srcs[1], ins))
                    expand(target + 1, True, depth + 1)
                    if op == R.D3DSIO_CALLNZ:
                        out.append(("endif",))
                elif op in (R.D3DSIO_NOP, R.D3DSIO_PHASE):
                    pass            # ps_1_4's phase marker changes no value the VM keeps
                else:
                    out.append(("ins", ins))
                if len(out) > MAX_INSTRUCTIONS:
                    raise _err("more than %d instructions after inlining calls" % MAX_INSTRUCTIONS, ins)
                n += 1

        expand(0, False, 0)
        del main_end
        return out

    FLOW = {R.D3DSIO_IF, R.D3DSIO_IFC, R.D3DSIO_ELSE, R.D3DSIO_ENDIF, R.D3DSIO_REP, R.D3DSIO_ENDREP,
            R.D3DSIO_LOOP, R.D3DSIO_ENDLOOP, R.D3DSIO_BREAK, R.D3DSIO_BREAKC, R.D3DSIO_BREAKP}

    def is_uniform_src(self, src):
        return src.reg_type in CONST_TYPES and src.rel is None

    def dynamic_if(self, item):
        """Whether an if-like item decides per lane."""
        if item[0] == "if_cond":
            src = item[1]
            return src.reg_type == R.D3DSPR_PREDICATE
        ins = item[1]
        if ins.opcode == R.D3DSIO_IF:
            return ins.srcs[0].reg_type == R.D3DSPR_PREDICATE
        return not (self.is_uniform_src(ins.srcs[0]) and self.is_uniform_src(ins.srcs[1]))

    def prescan_loops(self, items):
        """Mark loops whose lanes can leave at different times (a break under a per-lane
        condition): their bodies write with the execution mask."""
        self.loop_dynamic = {}
        stack = []                    # ("loop", index, flag list) or ("if", dynamic)
        for n, item in enumerate(items):
            kind = item[0]
            ins = item[1] if kind == "ins" else None
            op = ins.opcode if ins is not None else None
            if kind == "if_cond" or op in (R.D3DSIO_IF, R.D3DSIO_IFC):
                stack.append(["if", self.dynamic_if(item if kind == "if_cond" else ("ins", ins))])
            elif kind == "endif" or op == R.D3DSIO_ENDIF:
                stack.pop()
            elif op in (R.D3DSIO_LOOP, R.D3DSIO_REP):
                stack.append(["loop", n, False])
            elif op in (R.D3DSIO_ENDLOOP, R.D3DSIO_ENDREP):
                frame = stack.pop()
                self.loop_dynamic[frame[1]] = frame[2]
            elif op in (R.D3DSIO_BREAK, R.D3DSIO_BREAKC, R.D3DSIO_BREAKP):
                dynamic = op == R.D3DSIO_BREAKP or (
                    op == R.D3DSIO_BREAKC and not (self.is_uniform_src(ins.srcs[0]) and self.is_uniform_src(ins.srcs[1])))
                for frame in reversed(stack):
                    if frame[0] == "loop":
                        if dynamic:
                            frame[2] = True
                        break
                    if frame[1]:
                        dynamic = True

    def condition_mask(self, src, negate, ins):
        """The mask of an if/callnz/breakp operand: a bool constant or a predicate component."""
        neg = negate ^ (src.modifier == R.D3DSPSM_NOT)
        if src.reg_type == R.D3DSPR_CONSTBOOL:
            return self.bool_mask(src.index, neg), False
        if src.reg_type == R.D3DSPR_PREDICATE:
            return self.get((R.D3DSPR_PREDICATE, 0, src.swizzle[0])), neg
        raise _err("condition register type %d" % src.reg_type, ins)

    def compare(self, ins):
        op = CMP_OPS.get(ins.comparison)
        if op is None:
            raise _err("comparison %d" % ins.comparison, ins)
        cache = {}
        a = self.src_value(ins.srcs[0], 0, ins, cache)
        b = self.src_value(ins.srcs[1], 0, ins, cache)
        return self.emit(op, a, b)

    def flow(self, item):
        kind = item[0]
        if kind == "if_cond":
            src, ins = item[1], item[2]
            mask, neg = self.condition_mask(src, False, ins)
            self.open_if(mask, neg, dynamic=src.reg_type == R.D3DSPR_PREDICATE)
        elif kind == "endif":
            self.close_if()
        else:
            raise AssertionError(kind)

    def open_if(self, mask, negate, dynamic):
        dynamic = dynamic and mask not in self.uniform      # a uniform condition jumps
        end = self.label()
        if dynamic:
            self.enter_block("dyn", True)
            self.control("ifn" if negate else "if", mask, end)
            self.blocks[-1].update(end=end, has_else=False)
        else:
            if negate:
                mask = self.emit("mnot", mask)
            self.enter_block("static", False)
            self.control("jmz", mask, end)
            self.blocks[-1].update(end=end, has_else=False)

    def else_(self):
        b = self.blocks[-1]
        new_end = self.label()
        if b["kind"] == "dyn":
            self.place(b["end"])
            self.control("else", new_end)
        else:
            self.control("jmp", new_end)
            self.place(b["end"])
        b["end"] = new_end
        b["has_else"] = True

    def close_if(self):
        b = self.blocks[-1]
        self.place(b["end"])
        if b["kind"] == "dyn":
            self.control("endif")
        self.leave_block()

    def instruction_group(self, group):
        first = group[0]
        op = first.opcode
        if op in self.FLOW:
            if len(group) > 1:
                raise _err("co-issued flow control", first)
            return self.flow_ins(first)
        self.count()
        results = []
        for k, ins in enumerate(group):
            if (k == 1 and ins.opcode == R.D3DSIO_CND and self.v.is_ps and self.v.major == 1
                    and self.v.minor < 4 and ins.dst.write_mask & 0x7):
                # Wine visual.c cnd_test (on Windows): a co-issued cnd writing .rgb in ps_1_1 -
                # ps_1_3 selects its second source whatever src0 holds
                cache = {}
                results.append((ins, {c: self.src_value(ins.srcs[1], c, ins, cache) for c in ins.dst.components}))
                continue
            results.append((ins, self.compute(ins)))
        if not self.top or not self.optimize:
            # inside a block (and always without optimisation) the writes go to home registers
            # one after another: a value that is itself a home this group overwrites
            # (mov r0.xy, r0.yx) is copied first
            targets = set()
            for ins, vals in results:
                if ins.dst is not None and ins.dst.rel is None:
                    for c in vals:
                        key = (ins.dst.reg_type, ins.dst.index, c)
                        if key in self.home:
                            targets.add(self.home[key])
            copies = {}
            for ins, vals in results:
                for c, v in vals.items():
                    if v in targets:
                        if v not in copies:
                            copies[v] = self.emit("mov", v)
                        vals[c] = copies[v]
        for ins, vals in results:
            cache = {}
            for c, v in vals.items():
                self.assign(ins.dst, c, v, ins, ins.predicate, cache)
        if self.effect:
            self.close_count()
            self.effect = False

    def flow_ins(self, ins):
        op = ins.opcode
        if op not in (R.D3DSIO_ELSE, R.D3DSIO_ENDIF):
            self.count()                  # R27: endloop/endrep count each pass
        self.close_count()
        if op == R.D3DSIO_IF:
            mask, neg = self.condition_mask(ins.srcs[0], False, ins)
            self.open_if(mask, neg, dynamic=ins.srcs[0].reg_type == R.D3DSPR_PREDICATE)
        elif op == R.D3DSIO_IFC:
            m = self.compare(ins)
            self.open_if(m, False, dynamic=m not in self.uniform)
        elif op == R.D3DSIO_ELSE:
            self.else_()
        elif op == R.D3DSIO_ENDIF:
            self.close_if()
        elif op in (R.D3DSIO_LOOP, R.D3DSIO_REP):
            ireg = ins.srcs[1] if op == R.D3DSIO_LOOP else ins.srcs[0]
            self.int_consts.add(ireg.index)
            dynamic = self.loop_dynamic.get(self.item_n, False)
            self.enter_block("loop", dynamic)
            body, exit_ = self.label(), self.label()
            self.control("loop" if op == R.D3DSIO_LOOP else "rep", ireg.index, exit_)
            self.place(body)
            self.blocks[-1].update(body=body, exit=exit_)
        elif op in (R.D3DSIO_ENDLOOP, R.D3DSIO_ENDREP):
            b = self.blocks[-1]
            self.control("endloop", b["body"])
            self.place(b["exit"])
            self.leave_block()
        elif op == R.D3DSIO_BREAK:
            self.control("brk")
        elif op == R.D3DSIO_BREAKC:
            self.control("brkc", self.compare(ins))
        elif op == R.D3DSIO_BREAKP:
            mask, neg = self.condition_mask(ins.srcs[0], False, ins)
            if neg:
                mask = self.emit("mnot", mask)
            self.control("brkc", mask)
        else:
            raise AssertionError(op)

    def compute(self, ins):
        """{destination component: value} of an arithmetic instruction (sources read now)."""
        op = ins.opcode
        dst = ins.dst
        comps = dst.components if dst is not None else ()
        cache = {}

        def s(k, c):
            return self.src_value(ins.srcs[k], c, ins, cache)

        def per_comp(vm_op, nsrc):
            out = {}
            memo = {}
            for c in comps:
                args = tuple(s(k, c) for k in range(nsrc))
                if args not in memo:
                    memo[args] = self.emit(vm_op, *args)
                out[c] = memo[args]
            return out

        simple = {R.D3DSIO_ADD: ("add", 2), R.D3DSIO_SUB: ("sub", 2), R.D3DSIO_MUL: ("mul", 2),
                  R.D3DSIO_MAD: ("mad", 3), R.D3DSIO_MIN: ("min", 2), R.D3DSIO_MAX: ("max", 2),
                  R.D3DSIO_SLT: ("slt", 2), R.D3DSIO_SGE: ("sge", 2), R.D3DSIO_CMP: ("cmp", 3),
                  R.D3DSIO_CND: ("cnd", 3), R.D3DSIO_LRP: ("lrp", 3), R.D3DSIO_FRC: ("frc", 1),
                  R.D3DSIO_ABS: ("abs", 1), R.D3DSIO_SGN: ("sgn", 1), R.D3DSIO_RCP: ("rcp", 1),
                  R.D3DSIO_RSQ: ("rsq", 1), R.D3DSIO_EXP: ("exp", 1), R.D3DSIO_LOG: ("log", 1),
                  R.D3DSIO_LOGP: ("log", 1), R.D3DSIO_POW: ("pow", 2)}
        if op in (R.D3DSIO_MOV, R.D3DSIO_MOVA):
            if self.is_vs() and dst.reg_type == R.D3DSPR_ADDR:
                # R19: vs_1_1 "mov a0" floors, mova rounds
                vm_op = "mova" if op == R.D3DSIO_MOVA or self.v.major >= 2 else "movaf"
                return per_comp(vm_op, 1)
            return {c: s(0, c) for c in comps}
        if op == R.D3DSIO_EXPP:
            if self.v.major >= 2:
                return per_comp("exp", 1)
            x = s(0, 0)
            out = {}
            for c in comps:
                if c == 0:
                    out[c] = self.emit("exp", self.emit("flr", x))
                elif c == 1:
                    out[c] = self.emit("frc", x)
                elif c == 2:
                    out[c] = self.emit("exp", x)
                else:
                    out[c] = self.lit(1.0)
            return out
        if op in simple:
            name, nsrc = simple[op]
            return per_comp(name, nsrc)
        if op in (R.D3DSIO_DP3, R.D3DSIO_DP4):
            n = 3 if op == R.D3DSIO_DP3 else 4
            v = self.emit("dp%d" % n, *[s(0, k) for k in range(n)], *[s(1, k) for k in range(n)])
            return {c: v for c in comps}
        if op == R.D3DSIO_DP2ADD:
            v = self.emit("dp2add", s(0, 0), s(0, 1), s(1, 0), s(1, 1), s(2, 0))
            return {c: v for c in comps}
        if op in (R.D3DSIO_M4x4, R.D3DSIO_M4x3, R.D3DSIO_M3x4, R.D3DSIO_M3x3, R.D3DSIO_M3x2):
            n, cols = {R.D3DSIO_M4x4: (4, 4), R.D3DSIO_M4x3: (4, 3), R.D3DSIO_M3x4: (3, 4),
                       R.D3DSIO_M3x3: (3, 3), R.D3DSIO_M3x2: (3, 2)}[op]
            a = [s(0, k) for k in range(n)]
            out = {}
            for c in comps:
                if c >= cols:
                    continue
                row = replace(ins.srcs[1], index=ins.srcs[1].index + c)
                rcache = {}
                b = [self.src_value(row, k, ins, rcache) for k in range(n)]
                out[c] = self.emit("dp%d" % n, *a, *b)
            return out
        if op == R.D3DSIO_NRM:
            x, y, z = s(0, 0), s(0, 1), s(0, 2)
            if 3 in comps:
                f = self.emit("nrmf", x, y, z)
                return {c: self.emit("mul", s(0, c), f) for c in comps}
            d = self.emit("nrm3", x, y, z)
            return {c: d[c] for c in comps}
        if op == R.D3DSIO_CRS:
            d = self.emit("crs", s(0, 0), s(0, 1), s(0, 2), s(1, 0), s(1, 1), s(1, 2))
            return {c: d[c] for c in comps if c < 3}
        if op == R.D3DSIO_LIT:
            out = {}
            ly = lz = None
            if 1 in comps or 2 in comps:
                ly, lz = self.emit("lit", s(0, 0), s(0, 1), s(0, 3))
            for c in comps:
                out[c] = self.lit(1.0) if c in (0, 3) else (ly if c == 1 else lz)
            return out
        if op == R.D3DSIO_DST:
            out = {}
            for c in comps:
                if c == 0:
                    out[c] = self.lit(1.0)
                elif c == 1:
                    out[c] = self.emit("mul", s(0, 1), s(1, 1))
                elif c == 2:
                    out[c] = s(0, 2)
                else:
                    out[c] = s(1, 3)
            return out
        if op == R.D3DSIO_SINCOS:
            cs, sn = self.emit("sincos", s(0, comps[0] if comps else 0))
            return {c: (cs if c == 0 else sn) for c in comps if c < 2}
        if op == R.D3DSIO_SETP:
            name = CMP_OPS[ins.comparison]
            return {c: self.emit(name, s(0, c), s(1, c)) for c in comps}
        if op == R.D3DSIO_TEXKILL:
            self.kills = True
            ncomp = 4 if self.v.major >= 2 else 3        # R24
            reg = replace_src_of(dst)
            for c in range(ncomp):
                self.control("kill", self.src_value(reg, c, ins, cache))
                self.effect = True
            return {}
        if op == R.D3DSIO_TEXCOORD:
            if self.v.major == 1 and self.v.minor < 4:
                # ps_1_1 - 1_3 texcoord tN: the texture coordinate, saturated
                return {c: self.emit("sat", self.get((R.D3DSPR_TEXTURE, dst.index, c))) for c in comps}
            return {c: s(0, c) for c in comps}            # ps_1_4 texcrd
        raise _err("%s is not supported by the shader VM" % ins.name, ins)

    # ---- the end: peephole, liveness, allocation, emission ----

    def finish(self):
        if self.blocks:
            raise _err("unbalanced flow control after lowering")
        outputs = {}
        for key in set(self.cur) | set(self.home):
            if _is_output(self.v, key[0]):
                outputs[key] = self.cur.get(key, self.home.get(key))
        if self.v.is_ps and self.v.major == 1:
            # ps_1_x: the colour is r0
            for c in range(4):
                key = (R.D3DSPR_TEMP, 0, c)
                if key in self.cur or key in self.home:
                    outputs[(R.D3DSPR_COLOROUT, 0, c)] = self.cur.get(key, self.home.get(key))
        if self.pinned_out is not None:
            for j in range(12):
                for c in range(4):
                    outputs[(R.D3DSPR_OUTPUT, j, c)] = self.pinned_out[4 * j + c]
        arrays = {}
        if self.pinned_in is not None:
            arrays["in"] = self.pinned_in
        if self.pinned_out is not None:
            arrays["out"] = self.pinned_out
        if self.optimize:
            external = set(outputs.values())
            body = fold_moves(fold_negations(self.code, external), external)
            pro, body = dead_code(self.pro, body, set(outputs.values()), arrays)
        else:
            pro, body = self.pro, self.code
        return self.allocate(pro, body, outputs, arrays)

    def allocate(self, pro, body, outputs, arrays):
        array_regs = {v for a in arrays.values() for v in a}
        input_vregs = set(self.inputs.values())
        live = liveness(body, set(outputs.values()), arrays)
        live_in = live[0] if body else set(outputs.values())
        # R25: what may be read before any write starts each block at 0
        zero = sorted(v for v in live_in if v not in input_vregs and v not in self.uniform and v not in array_regs)
        if self.pinned_out is not None:
            zero = sorted(set(zero) | set(self.pinned_out))
        # an output some lanes may leave unwritten starts at its stage default (docs/shader-
        # arithmetic.md, stage boundaries): vs_1_x / vs_2_x oD0 (1, 1, 1, 1), oT# w 1, oPts the
        # render state's point size - an input the stage supplies, (D3DSPR_RASTOUT, 2, 0) in
        # ``inputs``; everything else 0 (R25)
        home_key = {v: k for k, v in self.home.items()}
        init = []
        for v in zero:
            d = output_default(self.v, home_key.get(v))
            if d is None:
                self.inputs[home_key[v]] = v
                input_vregs.add(v)
            else:
                init.append(VIns("movi", [v, d]))
        body = init + body
        live = liveness(body, set(outputs.values()), arrays)
        phys = {}
        nphys = 0
        for a in arrays.values():
            for v in a:
                phys[v] = nphys
                nphys += 1
        intervals = {}
        # the prologue runs once, before the body's blocks, at positions below the body's: a
        # value only the prologue reads frees its register for the body; one the body (or the
        # stage, through the outputs) reads lives through the whole body, which runs again for
        # every block
        npro = len(pro)
        for k, ins in enumerate(pro):
            for v in ins.regs("s"):
                _extend(intervals, v, 2 * (k - npro) - 2)
            for d in ins.regs("d"):
                _extend(intervals, d, 2 * (k - npro) - 1)
        for v in self.uniform & live[0]:
            if v in intervals:
                _extend(intervals, v, 2 * len(body) + 1)
        for n, ins in enumerate(body):
            for v in live[n]:
                _extend(intervals, v, 2 * n)
            for v in live[n + 1]:
                _extend(intervals, v, 2 * n + 1)
            for d in ins.regs("d"):
                _extend(intervals, d, 2 * n + 1)
        for v in live[len(body)]:             # what the stage reads after the body (also
            _extend(intervals, v, 2 * len(body))   # an empty one: inputs passed straight through)
        for v in input_vregs:
            if v in intervals:
                _extend(intervals, v, -1)
        free, active, top = [], [], nphys
        for v, (start, end) in sorted(intervals.items(), key=lambda kv: kv[1]):
            if v in phys:
                continue
            if not self.optimize:            # every value its own register
                phys[v] = top
                top += 1
                continue
            still = []
            for e, r in active:
                if e < start:
                    free.append(r)
                else:
                    still.append((e, r))
            active = still
            if free:
                free.sort()
                r = free.pop(0)
            else:
                r = top
                top += 1
            phys[v] = r
            active.append((end, r))
        nregs = max(top, nphys, 1)
        a = Assembler()

        def emit_list(lst):
            for ins in lst:
                if ins.op == "label":
                    a.label(ins.args[0])
                    continue
                sig = OPS[ins.op][1]
                args = []
                for k, x in zip(sig, ins.args):
                    if k in "ds":
                        args.append(phys.setdefault(x, 0) if x in phys else _unallocated(x))
                    elif isinstance(x, tuple) and x[0] in arrays:
                        args.append(phys[arrays[x[0]][0]] + x[1])
                    else:
                        args.append(x)
                a.op(ins.op, *args, masked=ins.masked)

        emit_list(pro)
        if pro:
            a.body()
        else:
            a.body_at = 0
        emit_list(body)
        words, start = a.finish()
        prog = Program(words, start, nregs)
        inputs = {k: phys[v] for k, v in self.inputs.items() if v in phys and (v in live[0] or v in array_regs)}
        outs = {k: phys[v] for k, v in outputs.items() if v in phys}
        sem_in, sem_out = {}, {}
        for ins in self.p.dcls:
            d = ins.dcl
            if ins.dst.reg_type == R.D3DSPR_INPUT:
                sem_in[(d.usage, d.usage_index)] = ins.dst.index
            elif ins.dst.reg_type == R.D3DSPR_OUTPUT and self.v.is_vs and self.v.major >= 3:
                sem_out[(d.usage, d.usage_index)] = ins.dst.index
        return Lowered(prog, self.v, inputs, outs, tuple(sorted(self.float_consts)), self.relative_consts,
                       tuple(sorted(self.int_consts)), tuple(sorted(self.bool_consts)), dict(self.defs),
                       dict(self.defis), dict(self.defbs), self.kills, sem_in, sem_out,
                       sum(1 for i in pro), sum(1 for i in body if i.op != "label"), self.budget,
                       self.tree)


def _unallocated(x):
    raise AssertionError("value %r has no register" % (x,))


def _extend(intervals, v, pos):
    if v in intervals:
        s, e = intervals[v]
        intervals[v] = (min(s, pos), max(e, pos))
    else:
        intervals[v] = (pos, pos)


def replace_src_of(dst):
    from ..shader.model import Src
    return Src(dst.reg_type, dst.index)


def output_default(v, key):
    """The value an output component holds where a lane does not write it (docs/shader-
    arithmetic.md, stage boundaries): a float, or None for oPts (the render state's point
    size, which the stage supplies). key: (reg_type, index, component) or None (no output)."""
    if key is None or not v.is_vs or v.major >= 3:
        return 0.0
    rt, index, c = key
    if rt == R.D3DSPR_ATTROUT and index == 0:
        return 1.0                                     # oD0
    if rt == R.D3DSPR_TEXCRDOUT and c == 3:
        return 1.0                                     # oT#.w
    if rt == R.D3DSPR_RASTOUT and index == R.D3DSRO_POINT_SIZE:
        return None                                    # oPts
    return 0.0


def _is_output(v, rt):
    if v.is_vs:
        return rt in (R.D3DSPR_RASTOUT, R.D3DSPR_ATTROUT, R.D3DSPR_OUTPUT)
    return rt in (R.D3DSPR_COLOROUT, R.D3DSPR_DEPTHOUT)


def fold_negations(code, external):
    """add d, a, (neg t, x) -> sub d, a, x and mad d, a, b, (neg t, x) -> msub d, a, b, x when
    the negation has no other reader - not even the stage, through the outputs (external) -
    (the same IEEE result: a + (-x) rounds exactly as a - x)."""
    defs, uses = {}, {}
    for n, ins in enumerate(code):
        if ins.op == "label":
            continue
        for d in ins.regs("d"):
            defs.setdefault(d, []).append(n)
        for s_ in ins.regs("s"):
            uses.setdefault(s_, []).append(n)
    out = list(code)
    dead = set()
    for p, ins in enumerate(code):
        if ins.op != "neg" or ins.masked:
            continue
        t, x = ins.args
        if t in external or len(defs.get(t, ())) != 1 or len(uses.get(t, ())) != 1:
            continue
        q = uses[t][0]
        use = out[q]
        if q <= p:
            continue
        if use.op == "add" and use.args[1] != use.args[2]:
            d, a, b = use.args
            new = VIns("sub", [d, b if a == t else a, x], use.masked)
        elif use.op == "mad" and use.args[3] == t and t not in use.args[1:3]:
            # a (x) b + (-x) rounds as a (x) b - x
            new = VIns("msub", use.args[:3] + [x], use.masked)
        else:
            continue
        if any(x in out[m].regs("d") or out[m].op in PURE_EXCLUDED or out[m].op == "label"
               for m in range(p + 1, q) if m not in dead):
            continue
        out[q] = new
        dead.add(p)
    return [ins for n, ins in enumerate(out) if n not in dead]


def fold_moves(code, external):
    """mov h, t where t is a temporary written once, just before in the same straight-line
    run, and read only by this mov (not by the stage either: external): compute into h
    directly."""
    defs, uses = {}, {}
    for n, ins in enumerate(code):
        if ins.op == "label":
            continue
        for d in ins.regs("d"):
            defs.setdefault(d, []).append(n)
        for s in ins.regs("s"):
            uses.setdefault(s, []).append(n)
    out = list(code)
    dead = set()
    for q, ins in enumerate(code):
        if ins.op != "mov":
            continue
        h, t = ins.args
        if t in external or len(defs.get(t, ())) != 1 or uses.get(t) != [q]:
            continue
        p = defs[t][0]
        if p >= q or p in dead or out[p].masked:
            continue
        ok = True
        for m in range(p + 1, q):
            between = out[m]
            if m in dead:
                continue
            if between.op in ("label",) or between.op in PURE_EXCLUDED:
                ok = False
                break
            if h in between.regs("s") or h in between.regs("d"):
                ok = False
                break
        src = out[p]
        if not ok or h in src.regs("d"):
            continue
        sig = OPS[src.op][1]
        args = [h if (k == "d" and a == t) else a for k, a in zip(sig, src.args)]
        out[p] = VIns(src.op, args, ins.masked)
        dead.add(q)
        defs[h] = defs.get(h, []) + [p]
    return [ins for n, ins in enumerate(out) if n not in dead]


def _successors(body):
    """Successor instruction indices of each body instruction (len(body) = the end)."""
    pos = {ins.args[0]: n for n, ins in enumerate(body) if ins.op == "label"}
    succ = []
    loops = []                      # stack of (body index, exit index)
    for n, ins in enumerate(body):
        nxt = n + 1
        op = ins.op
        if op in ("if", "ifn"):
            succ.append([nxt, pos[ins.args[1]]])
        elif op == "else":
            succ.append([nxt, pos[ins.args[0]]])
        elif op in ("loop", "rep"):
            loops.append(pos[ins.args[1]])
            succ.append([nxt, pos[ins.args[1]]])
        elif op == "endloop":
            loops.pop()
            succ.append([nxt, pos[ins.args[0]]])
        elif op in ("brk", "brkc"):
            succ.append([nxt, loops[-1]])
        elif op == "budget":
            succ.append([nxt, len(body)])   # the lanes that stop here end the program
        elif op == "jmp":
            succ.append([pos[ins.args[0]]])
        elif op == "jmz":
            succ.append([nxt, pos[ins.args[1]]])
        elif op == "end":
            succ.append([])
        else:
            succ.append([nxt])
    return succ


def _uses_defs(ins, arrays):
    uses = set(ins.regs("s"))
    defs = set(ins.regs("d"))
    if ins.masked:
        uses |= defs                 # a masked write keeps the other lanes' old value
        defs = set()
    if ins.op == "rld":
        uses |= set(arrays[ins.args[1][0]])
    if ins.op == "rst":
        uses |= set(arrays[ins.args[0][0]])
    return uses, defs


def liveness(body, live_out_end, arrays):
    """live[n]: the values live before instruction n; live[len(body)] those live at the end."""
    succ = _successors(body)
    n = len(body)
    ud = [_uses_defs(ins, arrays) for ins in body]
    live = [set() for _ in range(n + 1)]
    live[n] = set(live_out_end)
    changed = True
    while changed:
        changed = False
        for i in range(n - 1, -1, -1):
            out = set()
            for s in succ[i]:
                out |= live[s]
            uses, defs = ud[i]
            new = uses | (out - defs)
            if new != live[i]:
                live[i] = new
                changed = True
    return live


def dead_code(pro, body, outputs, arrays):
    """Remove instructions whose results nobody reads (body, then prologue)."""
    while True:
        live = liveness(body, outputs, arrays)
        succ = _successors(body)
        keep = []
        for n, ins in enumerate(body):
            if ins.op in PURE_EXCLUDED or ins.op == "label":
                keep.append(ins)
                continue
            out = set()
            for s in succ[n]:
                out |= live[s]
            if any(d in out for d in ins.regs("d")):
                keep.append(ins)
        if len(keep) == len(body):
            break
        body = keep
    needed = set(outputs)
    for ins in body:
        needed |= _uses_defs(ins, arrays)[0]
    kept = []
    for ins in reversed(pro):
        if any(d in needed for d in ins.regs("d")):
            kept.append(ins)
            needed |= set(ins.regs("s"))
    return kept[::-1], body


def lower(program, optimize=True):
    """Lower a validated d3d9emu.shader Program to the VM (a Lowered). optimize=False keeps
    every D3D9 register in its own VM registers, written by moves, and computes everything per
    block (no renaming, hoisting, folding, dead code removal or register sharing): the same
    arithmetic in the plainest form, for comparing against the optimised program.

    R27: a program that could run more than MAX_EXECUTED instructions counts them (``counts``).
    When that depends on int constants the device sets, the result is the uncounted program,
    with the counted one in ``counted``: ``for_constants(i)`` picks the one a draw needs."""
    low = _Lowerer(program, optimize).lower()
    if not low.counts and executed_bound(low.count_tree, low.defis) > MAX_EXECUTED:
        low.counted = _Lowerer(program, optimize, budget=True).lower()
    return low


def _compact(tree):
    """Adjacent counts summed (a tree for executed_bound)."""
    out = []
    for x in tree:
        if isinstance(x, int):
            if out and isinstance(out[-1], int):
                out[-1] += x
            else:
                out.append(x)
        else:
            out.append((x[0], x[1], _compact(x[2])))
    return out


def executed_bound(tree, ints, unknown=255):
    """The most D3D9 instructions one lane executes (R27) for the loop counts of ints: {int
    register: (count, ...)} (a register it lacks counts ``unknown``) or the (n, 4) array a draw
    runs with (a register past its end counts 0, as the VM reads it). ints=None: every count
    255."""
    total = 0
    for x in tree:
        if isinstance(x, int):
            total += x
            continue
        k = x[1]
        if ints is None:
            cnt = 255
        elif isinstance(ints, dict):
            cnt = int(ints[k][0]) if k in ints else unknown
        else:
            cnt = int(ints[k][0]) if k < len(ints) else 0
        cnt = min(max(cnt, 0), 255)
        total += 1 + cnt * (executed_bound(x[2], ints) + 1)
    return total
