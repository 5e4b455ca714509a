"""The reference shader executor: a decoded, validated Program (d3d9emu.shader.model) run over N
lanes at once in numpy float64 — all the vertices of a draw, or all the fragments of a batch.

``execute(program, constants, inputs, n, misc=None)`` walks the program's statements in order:

- registers are (n, 4) float64 arrays, components x, y, z, w. Values entering the program
  (inputs, constants, def literals) are flushed (R1); every result is computed by the rules of
  docs/shader-arithmetic.md (d3d9emu/shader/rules.py: the special cases as the table says,
  the rest exactly) and kept in the float32 range (rules.fix);
- flow control runs per lane with masks: ``if b#`` / ``callnz b#`` / loop counts are uniform
  (the constants), ``if p0``, ``ifc``, ``breakc``, ``breakp``, ``callnz p0`` decide per lane
  (R22); a lane that breaks leaves the innermost loop, one that returns leaves its subroutine,
  ``ret`` in the main program ends the lane's program;
- ``loop aL, i#`` / ``rep i#`` counts are clamped as R21 says; aL is the innermost loop's;
- relative addressing through a0 (per lane) and aL reads 0 outside the register file and writes
  nothing there (R20);
- source modifiers (R17), ``_sat`` (R11), ps_1_x shifts (R18), predication (R23), co-issue (the
  pair reads its sources before either writes), texkill (R24: the lane is marked killed and
  runs on, its results are dropped by the caller);
- every lane executes at most ``MAX_EXECUTED`` instructions (D3DCAPS9.MaxVShaderInstructions-
  Executed / MaxPShaderInstructionsExecuted): each instruction it runs counts one — arithmetic
  and flow control alike, and each pass through a loop's end — and a lane that reaches the
  budget stops there, keeping what it has written.

Inputs are given by register: ``{(D3DSPR_INPUT, i): (n, 4)}`` (vertex inputs, pixel colour or
ps_3_0 inputs), ``{(D3DSPR_TEXTURE, i): (n, 4)}`` (ps_1_x / ps_2_x texture coordinates);
``misc`` holds ``{0: vPos, 1: vFace}`` as (n, 4) arrays for ps_3_0. A missing input reads 0
(R25). ``constants`` has ``f`` (float32 (k, 4)), ``i`` (int (m, 4)) and ``b`` (bool (m,)), the
device's registers (a d3d9emu.shader.objects.ConstantSnapshot); the program's def, defi and defb
values take precedence over them. The result is an :class:`Result`: ``outputs`` {(reg_type, index): (n, 4)} of every
output register (ps_1_x: r0 as D3DSPR_COLOROUT 0; texdepth/texm3x2depth as D3DSPR_DEPTHOUT),
``written`` {(reg_type, index): (n, 4) bool} the components each lane wrote, and ``killed``
(n,) bool.
"""
import dataclasses

import numpy as np

from .._ffi import lib
from ..caps import MAX_INSTRUCTIONS_EXECUTED
from ..hresult import D3DError
from ..shader import rules
from ..shader.opcodes import COMPARISON_NAMES
from ..shader.validate import MATRIX_OPS

R = lib
MAX_EXECUTED = MAX_INSTRUCTIONS_EXECUTED

_OUTPUT_TYPES = {R.D3DSPR_RASTOUT, R.D3DSPR_ATTROUT, R.D3DSPR_TEXCRDOUT, R.D3DSPR_COLOROUT, R.D3DSPR_DEPTHOUT}
# D3DSPR_OUTPUT == D3DSPR_TEXCRDOUT: vs_3_0's o# registers share the number with oT#


class Result:
    def __init__(self, outputs, written, killed):
        self.outputs, self.written, self.killed = outputs, written, killed


# ---------------------------------------------------------------- structure
def _parse(code):
    """The main program and the subroutines {label: items} of a program's code. Items are
    ["ins", ins], ["if", ins, then, else], ["rep" | "loop", ins, body] and ["pair", ins0,
    ins1] for a co-issued pair."""
    main = []
    functions = {}
    stack = [("main", main, None)]
    current = main
    for ins in code:
        op = ins.opcode
        if op == R.D3DSIO_LABEL:
            current = []
            functions[ins.srcs[0].index] = current
            stack = [("fn", current, None)]
            continue
        top = stack[-1]
        items = top[1]
        if op in (R.D3DSIO_IF, R.D3DSIO_IFC):
            node = ["if", ins, [], []]
            items.append(node)
            stack.append(("if", node[2], node))
        elif op == R.D3DSIO_ELSE:
            stack[-1] = ("else", top[2][3], top[2])
        elif op == R.D3DSIO_ENDIF:
            stack.pop()
        elif op in (R.D3DSIO_REP, R.D3DSIO_LOOP):
            node = ["rep" if op == R.D3DSIO_REP else "loop", ins, []]
            items.append(node)
            stack.append(("loop", node[2], node))
        elif op in (R.D3DSIO_ENDREP, R.D3DSIO_ENDLOOP):
            stack.pop()
        elif ins.coissue and items and items[-1][0] == "ins":
            items[-1] = ["pair", items[-1][1], ins]
        else:
            items.append(["ins", ins])
    return main, functions


_PARSED = {}


def _parsed(program):
    key = id(program)
    hit = _PARSED.get(key)
    if hit is None or hit[0] is not program:
        hit = (program, _parse(program.code))
        if len(_PARSED) > 256:
            _PARSED.clear()
        _PARSED[key] = hit
    return hit[1]


class _Stop(Exception):
    """Every lane has finished (ret in main, or the instruction budget)."""


# ---------------------------------------------------------------- the run
class _Run:
    def __init__(self, program, consts, inputs, n, misc, textures=None):
        self.textures = textures                          # ref/texture_shader.ShaderTextures
        self.quads = bool(getattr(textures, "quads", False))
        self.p = program
        self.v = v = program.version
        self.n = n
        self.ps1 = v.is_ps and v.major == 1
        f = np.array(consts.f, np.float32)
        ci = np.array(consts.i, np.int64)
        cb = np.array(consts.b, bool)
        for ins in program.defs:                          # the program's own constants win
            k = ins.dst.index
            if ins.opcode == R.D3DSIO_DEF and k < len(f):
                f[k] = np.array(ins.raw_values, np.uint32).view(np.float32)
            elif ins.opcode == R.D3DSIO_DEFI and k < len(ci):
                ci[k] = ins.values
            elif ins.opcode == R.D3DSIO_DEFB and k < len(cb):
                cb[k] = bool(ins.values[0])
        f = rules.enter(f.astype(np.float64))
        if self.ps1:
            f = rules.ps1_constant(f)                    # R26
        self.cf = f
        self.ci = ci
        self.cb = cb
        self.inputs = {k: rules.enter(np.asarray(a, np.float64).reshape(n, 4)) for k, a in inputs.items()}
        self.misc = {k: rules.enter(np.asarray(a, np.float64).reshape(n, 4)) for k, a in (misc or {}).items()}
        self.temps = {}
        self.ps1_t = {}                                   # ps_1_1..1_3 t# registers (written by texcoord)
        self.outputs = {}
        self.written = {}
        self.a0 = np.zeros((n, 4), np.int64)
        self.p0 = np.zeros((n, 4), bool)
        self.aL = 0
        self.killed = np.zeros(n, bool)
        self.mask = np.ones(n, bool)
        self.disabled = np.zeros(n, bool)
        self.exited = np.zeros(n, bool)
        self.count = np.zeros(n, np.int64)
        self.broken = []
        self.returned = []
        self.pads = []                                    # ps_1_x texm3x* rows so far
        self.depth = None
        main, self.functions = _parsed(program)
        self.main = main

    def fail(self, ins, rule):
        return D3DError(R.D3DERR_INVALIDCALL, "shader %s, token %d (%s): %s" % (self.v, ins.offset, ins.name, rule))

    # --- lane bookkeeping
    def step(self):
        """Count one executed instruction for the active lanes; stop those at the budget."""
        m = self.mask
        self.count[m] += 1
        over = m & (self.count > MAX_EXECUTED)
        if over.any():
            self.exited |= over
            self.disabled |= over
            self.mask = m & ~over
        return self.mask.any()

    # --- registers
    def zeros(self):
        return np.zeros((self.n, 4))

    def reg_array(self, reg_type, index):
        """The (n, 4) value of a register read without relative addressing (None: 0)."""
        t = reg_type
        if t == R.D3DSPR_TEMP:
            return self.temps.get(index)
        if t == R.D3DSPR_INPUT:
            return self.inputs.get((R.D3DSPR_INPUT, index))
        if t == R.D3DSPR_CONST:
            if 0 <= index < len(self.cf):
                return np.broadcast_to(self.cf[index], (self.n, 4))
            return None
        if t == R.D3DSPR_TEXTURE and self.v.is_ps:
            if self.ps1 and self.v.minor < 4:
                return self.ps1_t.get(index)
            return self.inputs.get((R.D3DSPR_TEXTURE, index))
        if t == R.D3DSPR_MISCTYPE:
            return self.misc.get(index)
        if t in _OUTPUT_TYPES or t == R.D3DSPR_OUTPUT:
            return self.outputs.get((t, index))        # ps_1_x reads r0 as a temp; others never
        raise AssertionError("register type %d is not a value" % t)

    def rel_offset(self, rel):
        """Per-lane (n,) int64 offset of a relative operand."""
        if rel.is_loop:
            return np.full(self.n, self.aL, np.int64)
        return self.a0[:, rel.component]

    def gather(self, reg_type, base, offsets):
        """(n, 4) values of register base + offsets[lane] (R20: 0 outside the file)."""
        out = self.zeros()
        if reg_type == R.D3DSPR_CONST:
            idx = base + offsets
            ok = (idx >= 0) & (idx < len(self.cf))
            out[ok] = self.cf[idx[ok]]
            return out
        if reg_type == R.D3DSPR_INPUT:
            idx = base + offsets
            for k in np.unique(idx):
                arr = self.inputs.get((R.D3DSPR_INPUT, int(k)))
                if arr is not None:
                    sel = idx == k
                    out[sel] = arr[sel]
            return out
        raise AssertionError("relative read of register type %d" % reg_type)

    def read(self, s, ins):
        """The (n, 4) value of a source operand: register, swizzle, modifier."""
        if s.rel is not None:
            val = self.gather(s.reg_type, s.index, self.rel_offset(s.rel))
        else:
            val = self.reg_array(s.reg_type, s.index)
            if val is None:
                val = self.zeros()                      # R25
        if s.swizzle != (0, 1, 2, 3):
            val = val[:, list(s.swizzle)]
        m = s.modifier
        if m == R.D3DSPSM_NONE:
            return val
        if m == R.D3DSPSM_NEG:
            return rules.negate(val)
        if m == R.D3DSPSM_ABS:
            return rules.absolute(val)
        if m == R.D3DSPSM_ABSNEG:
            return rules.negate(rules.absolute(val))
        if m == R.D3DSPSM_BIAS:
            return rules.bias(val)
        if m == R.D3DSPSM_BIASNEG:
            return rules.negate(rules.bias(val))
        if m == R.D3DSPSM_SIGN:
            return rules.bx2(val)
        if m == R.D3DSPSM_SIGNNEG:
            return rules.negate(rules.bx2(val))
        if m == R.D3DSPSM_COMP:
            return rules.comp(val)
        if m == R.D3DSPSM_X2:
            return rules.x2(val)
        if m == R.D3DSPSM_X2NEG:
            return rules.negate(rules.x2(val))
        if m in (R.D3DSPSM_DZ, R.D3DSPSM_DW):
            # ps_1_4 texcrd/texld _dz, _dw: x and y divided by z or w (a zero divisor gives
            # FLT_MAX as rcp does)
            d = rules.rcp(val[:, 2 if m == R.D3DSPSM_DZ else 3])
            out = val.copy()
            out[:, 0] = rules.mul(val[:, 0], d)
            out[:, 1] = rules.mul(val[:, 1], d)
            return out
        raise self.fail(ins, "source modifier %d" % (m >> 24))

    def predicate_lanes(self, ins):
        """(n, 4) bool: the components the predicate lets each lane write (R23)."""
        pr = ins.predicate
        val = self.p0[:, list(pr.swizzle)]
        return ~val if pr.modifier == R.D3DSPSM_NOT else val

    def write(self, ins, value, dst=None):
        """Write an (n, 4) result (or an (n,) scalar, replicated) to the destination: shift,
        _sat, mask, predicate, the active lanes."""
        d = dst or ins.dst
        value = np.asarray(value, np.float64)
        if value.ndim == 1:
            value = np.repeat(value[:, None], 4, axis=1)
        if d.shift:
            value = rules.shift(value, d.shift)
        if d.saturate:
            value = rules.sat(value)
        comps = np.zeros(4, bool)
        comps[list(d.components)] = True
        lanes = np.repeat(self.mask[:, None], 4, axis=1) & comps[None, :]
        if ins.predicate is not None:
            lanes &= self.predicate_lanes(ins)
        self.store(d, value, lanes)

    def store(self, d, value, lanes):
        t = d.reg_type
        if t == R.D3DSPR_ADDR and self.v.is_vs:
            self.a0 = np.where(lanes, value.astype(np.int64), self.a0)
            return
        if t == R.D3DSPR_PREDICATE:
            self.p0 = np.where(lanes, value != 0, self.p0)
            return
        if d.rel is not None:                            # vs_3_0 o[aL + n], o[a0.c + n]
            idx = d.index + self.rel_offset(d.rel)
            for k in np.unique(idx):
                if 0 <= k < 12:
                    sel = (idx == k)[:, None] & lanes
                    self._put((R.D3DSPR_OUTPUT, int(k)), value, sel, self.outputs)
            return
        if t == R.D3DSPR_TEMP:
            self._put(d.index, value, lanes, self.temps)
            return
        if t == R.D3DSPR_TEXTURE and self.ps1:
            self._put(d.index, value, lanes, self.ps1_t)
            return
        self._put((t, d.index), value, lanes, self.outputs)

    def _put(self, key, value, lanes, table):
        old = table.get(key)
        if old is None:
            old = self.zeros()
        table[key] = np.where(lanes, value, old)
        if table is self.outputs:
            w = self.written.get(key)
            self.written[key] = lanes if w is None else (w | lanes)

    # --- flow
    def run(self):
        try:
            self.block(self.main)
        except _Stop:
            pass
        outputs = dict(self.outputs)
        if self.ps1 and 0 in self.temps:             # ps_1_x: the colour is r0
            outputs[(R.D3DSPR_COLOROUT, 0)] = self.temps[0]
            self.written[(R.D3DSPR_COLOROUT, 0)] = np.ones((self.n, 4), bool)
        if self.depth is not None:
            outputs[(R.D3DSPR_DEPTHOUT, 0)] = self.depth
            self.written.setdefault((R.D3DSPR_DEPTHOUT, 0), np.ones((self.n, 4), bool))
        return Result(outputs, self.written, self.killed)

    def block(self, items):
        for item in items:
            if not self.mask.any():
                if self.exited.all():
                    raise _Stop()
                return
            kind = item[0]
            if kind == "ins":
                self.instruction(item[1])
            elif kind == "pair":
                self.pair(item[1], item[2])
            elif kind == "if":
                self.if_block(item)
            else:
                self.loop_block(item)

    def bool_constant(self, s):
        value = bool(self.cb[s.index]) if 0 <= s.index < len(self.cb) else False
        return (not value) if s.modifier == R.D3DSPSM_NOT else value

    def condition(self, s):
        """(n,) bool of an if/callnz/breakp condition: b# (uniform) or p0.c (per lane)."""
        if s.reg_type == R.D3DSPR_CONSTBOOL:
            return np.full(self.n, self.bool_constant(s))
        val = self.p0[:, s.swizzle[0]]
        return ~val if s.modifier == R.D3DSPSM_NOT else val

    def compare_sources(self, ins):
        a = self.read(ins.srcs[0], ins)[:, 0]
        b = self.read(ins.srcs[1], ins)[:, 0]
        return rules.compare(ins.comparison, a, b, COMPARISON_NAMES)

    def if_block(self, item):
        _, ins, then_items, else_items = item
        if not self.step():
            return
        cond = self.compare_sources(ins) if ins.opcode == R.D3DSIO_IFC else self.condition(ins.srcs[0])
        saved = self.mask
        self.mask = saved & cond
        if self.mask.any():
            self.block(then_items)
        self.mask = saved & ~cond & ~self.disabled
        if else_items and self.mask.any():
            self.block(else_items)
        self.mask = saved & ~self.disabled

    def loop_block(self, item):
        kind, ins, body = item
        if not self.step():
            return
        s = ins.srcs[0] if kind == "rep" else ins.srcs[1]
        i = self.ci[s.index] if 0 <= s.index < len(self.ci) else np.zeros(4, np.int64)
        count = int(np.clip(i[0], 0, 255))                                    # R21
        start, stepv = int(np.clip(i[1], 0, 255)), int(np.clip(i[2], -128, 127))
        entry = self.mask
        outer_aL = self.aL
        self.broken.append(np.zeros(self.n, bool))
        try:
            for k in range(count):
                self.mask = entry & ~self.disabled
                if not self.mask.any():
                    break
                if kind == "loop":
                    self.aL = start + k * stepv
                self.block(body)
                self.mask = entry & ~self.disabled
                if self.mask.any() and not self.step():          # the pass through endloop/endrep
                    break
        finally:
            broken = self.broken.pop()
            self.disabled &= ~(broken & ~self.exited)
            self.aL = outer_aL
        self.mask = entry & ~self.disabled

    def call(self, ins, label, lanes):
        entry = self.mask
        self.mask = entry & lanes
        if self.mask.any():
            if len(self.returned) >= 8:           # the validator bounds nesting at 4
                raise self.fail(ins, "subroutine calls nested too deep")
            self.returned.append(np.zeros(self.n, bool))
            saved_aL = self.aL
            try:
                self.block(self.functions[label])
            finally:
                ret = self.returned.pop()
                self.disabled &= ~(ret & ~self.exited)
                self.aL = saved_aL
        self.mask = entry & ~self.disabled

    def instruction(self, ins):
        op = ins.opcode
        if op in (R.D3DSIO_NOP, R.D3DSIO_PHASE):
            return
        if not self.step():
            return
        if op == R.D3DSIO_BREAK:
            self.do_break(self.mask)
        elif op == R.D3DSIO_BREAKC:
            self.do_break(self.mask & self.compare_sources(ins))
        elif op == R.D3DSIO_BREAKP:
            self.do_break(self.mask & self.condition(ins.srcs[0]))
        elif op == R.D3DSIO_RET:
            m = self.mask
            if self.returned:
                self.returned[-1] |= m
            else:
                self.exited |= m                 # ret of the main program
            self.disabled |= m
            self.mask = np.zeros(self.n, bool)
        elif op == R.D3DSIO_CALL:
            self.call(ins, ins.srcs[0].index, np.ones(self.n, bool))
        elif op == R.D3DSIO_CALLNZ:
            self.call(ins, ins.srcs[0].index, self.condition(ins.srcs[1]))
        else:
            result = self.compute(ins)
            if result is not None:
                self.write(ins, result)

    def do_break(self, lanes):
        self.broken[-1] |= lanes
        self.disabled |= lanes
        self.mask = self.mask & ~lanes

    def pair(self, first, second):
        """A ps_1_x co-issued pair: both read their sources before either writes."""
        if not self.step():
            return
        r1 = self.compute(first)
        if second.opcode == R.D3DSIO_CND and self.v.minor < 4 and second.dst.write_mask & 0x7:
            # Wine visual.c cnd_test (on Windows): a co-issued cnd writing .rgb in ps_1_1 -
            # ps_1_3 always selects its second source, as if src0 > 0.5 held everywhere
            r2 = self.read(second.srcs[1], second)
        else:
            r2 = self.compute(second)
        if r1 is not None:
            self.write(first, r1)
        if r2 is not None:
            self.write(second, r2)

    # --- arithmetic
    def compute(self, ins):
        """The (n, 4) or (n,) result of an instruction, None for one that writes nothing."""
        op = ins.opcode
        srcs = ins.srcs

        def s(k):
            return self.read(srcs[k], ins)

        if op == R.D3DSIO_MOV:
            x = s(0)
            if ins.dst.reg_type == R.D3DSPR_ADDR and self.v.is_vs:
                return rules.mova(x, floor=True)        # R19: vs_1_1 mov a0 floors
            return x
        if op == R.D3DSIO_MOVA:
            return rules.mova(s(0))
        if op == R.D3DSIO_ADD:
            return rules.add(s(0), s(1))
        if op == R.D3DSIO_SUB:
            return rules.sub(s(0), s(1))
        if op == R.D3DSIO_MUL:
            return rules.mul(s(0), s(1))
        if op == R.D3DSIO_MAD:
            return rules.mad(s(0), s(1), s(2))
        if op == R.D3DSIO_DP3:
            return rules.dp(s(0), s(1), 3)
        if op == R.D3DSIO_DP4:
            return rules.dp(s(0), s(1), 4)
        if op == R.D3DSIO_DP2ADD:
            return rules.dp2add(s(0), s(1), s(2)[:, 0])
        if op in MATRIX_OPS:
            rows = MATRIX_OPS[op][0]
            n = 4 if op in (R.D3DSIO_M4x4, R.D3DSIO_M4x3) else 3
            a = s(0)
            out = self.zeros()
            for k in range(rows):
                row = self.read(dataclasses.replace(srcs[1], index=srcs[1].index + k), ins)
                out[:, k] = rules.dp(a, row, n)
            return out
        if op == R.D3DSIO_RCP:
            return rules.rcp(s(0)[:, 0])
        if op == R.D3DSIO_RSQ:
            return rules.rsq(s(0)[:, 0])
        if op == R.D3DSIO_EXP:
            return rules.exp2(s(0)[:, 0])
        if op == R.D3DSIO_EXPP:
            x = s(0)[:, 0]
            return rules.expp_vs11(x) if self.v.major == 1 else rules.exp2(x)
        if op in (R.D3DSIO_LOG, R.D3DSIO_LOGP):
            return rules.log2(s(0)[:, 0])                # R7: logp is log
        if op == R.D3DSIO_POW:
            return rules.pow_(s(0)[:, 0], s(1)[:, 0])
        if op == R.D3DSIO_MIN:
            return rules.vmin(s(0), s(1))
        if op == R.D3DSIO_MAX:
            return rules.vmax(s(0), s(1))
        if op == R.D3DSIO_SLT:
            return rules.slt(s(0), s(1))
        if op == R.D3DSIO_SGE:
            return rules.sge(s(0), s(1))
        if op == R.D3DSIO_SGN:
            return rules.sgn(s(0))
        if op == R.D3DSIO_ABS:
            return rules.absolute(s(0))
        if op == R.D3DSIO_FRC:
            return rules.frc(s(0))
        if op == R.D3DSIO_LRP:
            return rules.lrp(s(0), s(1), s(2))
        if op == R.D3DSIO_CMP:
            return rules.cmp(s(0), s(1), s(2))
        if op == R.D3DSIO_CND:
            return rules.cnd(s(0), s(1), s(2))
        if op == R.D3DSIO_LIT:
            return rules.lit(s(0))
        if op == R.D3DSIO_DST:
            return rules.dst(s(0), s(1))
        if op == R.D3DSIO_NRM:
            return rules.nrm(s(0))
        if op == R.D3DSIO_CRS:
            out = self.zeros()
            out[:, :3] = rules.crs(s(0), s(1))
            return out
        if op == R.D3DSIO_SINCOS:
            c, sn = rules.sincos(s(0)[:, 0])
            out = self.zeros()
            out[:, 0], out[:, 1] = c, sn
            return out
        if op == R.D3DSIO_SETP:
            return rules.compare(ins.comparison, s(0), s(1), COMPARISON_NAMES).astype(np.float64)
        if op == R.D3DSIO_TEXKILL:
            d = ins.dst
            if self.ps1 and d.reg_type == R.D3DSPR_TEXTURE:
                # ps_1_x texkill tN tests texture coordinate N (D3D9 texkill page), not the
                # t# register a ps_1_1 - 1_3 texture instruction would write
                tc = self.inputs.get((R.D3DSPR_TEXTURE, d.index))
                val = tc if tc is not None else self.zeros()
            else:
                val = self.read(_src_of(d), ins)
            ncomp = 3 if self.ps1 else 4                # R24
            with np.errstate(invalid="ignore"):
                kill = (val[:, :ncomp] < 0).any(axis=1)
            self.killed |= self.mask & kill
            return None
        if op == R.D3DSIO_TEXCOORD:
            if self.ps1 and self.v.minor < 4:           # texcoord tN: the coordinate, saturated
                tc = self.inputs.get((R.D3DSPR_TEXTURE, ins.dst.index))
                return rules.sat(tc if tc is not None else self.zeros())
            return s(0)                                 # ps_1_4 texcrd
        if op in (R.D3DSIO_TEXM3x2PAD, R.D3DSIO_TEXM3x3PAD, R.D3DSIO_TEXDP3, R.D3DSIO_TEXM3x3,
                  R.D3DSIO_TEXM3x2DEPTH):
            return self.texture_math(ins)
        if op == R.D3DSIO_TEXDEPTH:                     # ps_1_4: depth = r5.r / r5.g
            r5 = self.temps.get(5, self.zeros())
            self.set_depth(r5[:, 0], r5[:, 1])
            return None
        if op in (R.D3DSIO_TEX, R.D3DSIO_TEXLDL, R.D3DSIO_TEXLDD, R.D3DSIO_DSX, R.D3DSIO_DSY):
            return self.texture(ins)
        raise self.fail(ins, "%s is not run by the reference device yet (of the ps_1_x texture instructions "
                             "it runs tex, texld, texcoord, texcrd, texkill and the texm*/texdp3 arithmetic)"
                        % ins.name)

    # --- textures (ref/texture_shader.py)
    def derivatives(self, val):
        """(d/dx, d/dy) of (n, 4) lane values: across each 2x2 quad when the lanes are quads,
        else 0."""
        if not self.quads:
            return self.zeros(), self.zeros()
        from .texture_shader import quad_dx, quad_dy
        return quad_dx(val), quad_dy(val)

    def sample(self, index, uv, ddx, ddy, bias=None, lod=None):
        if self.textures is None:
            out = self.zeros()
            out[:, 3] = 1.0
            return out
        return self.textures.sample(index, uv, ddx, ddy, bias, lod)

    def texture(self, ins):
        op = ins.opcode
        v = self.v
        if op in (R.D3DSIO_DSX, R.D3DSIO_DSY):
            dx, dy = self.derivatives(self.read(ins.srcs[0], ins))
            return dx if op == R.D3DSIO_DSX else dy
        if op == R.D3DSIO_TEX and v.major == 1:
            if v.minor < 4:                              # tex tN: coordinate N, sampler N
                tc = self.inputs.get((R.D3DSPR_TEXTURE, ins.dst.index))
                coord = tc if tc is not None else self.zeros()
            else:                                        # ps_1_4 texld rN, src: sampler N
                coord = self.read(ins.srcs[0], ins)
            index = ins.dst.index
        else:
            coord = self.read(ins.srcs[0], ins)
            index = ins.srcs[1].index
        if op == R.D3DSIO_TEXLDL:
            return self.sample(index, coord[:, :3], self.zeros()[:, :3], self.zeros()[:, :3], lod=coord[:, 3])
        if op == R.D3DSIO_TEXLDD:
            ddx, ddy = self.read(ins.srcs[2], ins), self.read(ins.srcs[3], ins)
            return self.sample(index, coord[:, :3], ddx[:, :3], ddy[:, :3])
        bias = None
        uv = coord[:, :3]
        if ins.texld_flags & R.D3DSI_TEXLD_PROJECT:
            with np.errstate(divide="ignore", invalid="ignore"):
                uv = uv / coord[:, 3:4]
        elif ins.texld_flags & R.D3DSI_TEXLD_BIAS:
            bias = coord[:, 3]
        ddx, ddy = self.derivatives(np.concatenate([uv, np.zeros((self.n, 1))], axis=1))
        return self.sample(index, uv, ddx[:, :3], ddy[:, :3], bias)

    def texcoord_row(self, ins):
        """ps_1_x texm*/texdp3: dp3 of the texture coordinate of the destination stage with
        the source register's rgb."""
        tc = self.inputs.get((R.D3DSPR_TEXTURE, ins.dst.index))
        tc = tc if tc is not None else self.zeros()
        return rules.dp(tc, self.read(ins.srcs[0], ins), 3)

    def texture_math(self, ins):
        op = ins.opcode
        u = self.texcoord_row(ins)
        if op in (R.D3DSIO_TEXM3x2PAD, R.D3DSIO_TEXM3x3PAD):
            self.pads.append(u)
            return None
        if op == R.D3DSIO_TEXDP3:
            return u
        if op == R.D3DSIO_TEXM3x3:
            rows = (self.pads + [u])[-3:]
            self.pads = []
            out = np.ones((self.n, 4))
            for k, r in enumerate(rows):
                out[:, k] = r
            return out
        # texm3x2depth: depth = z / w of the two rows
        z = self.pads[-1] if self.pads else self.zeros()[:, 0]
        self.pads = []
        self.set_depth(z, u)
        return None

    def set_depth(self, z, w):
        """ps_1_x depth from z / w (w == 0 gives 1.0, the D3D9 texdepth rule)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            q = np.where(w == 0, 1.0, rules.fix(z / np.where(w == 0, 1.0, w)))
        d = self.depth if self.depth is not None else self.zeros()
        self.depth = np.where(self.mask[:, None], q[:, None], d)


def _src_of(d):
    from ..shader.model import Src
    return Src(d.reg_type, d.index)


def execute(program, constants, inputs, n, misc=None, textures=None):
    """Run ``program`` over n lanes (see the module docstring). ``textures``: what the s#
    registers sample (ref/texture_shader.ShaderTextures; with ``quads`` set the lanes are
    2x2 quads, four in a row, for derivatives); None samples (0, 0, 0, 1)."""
    return _Run(program, constants, inputs, n, misc, textures).run()
