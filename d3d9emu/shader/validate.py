"""The D3D9 validator's rules, per shader version, on a decoded Program.

``validate(program, limits=Limits(), allow_textures=False)`` raises
``D3DError(D3DERR_INVALIDCALL)`` naming the instruction's token offset and the rule broken;
``load(tokens, ...)`` decodes and validates. Sources: the D3D9 assembly reference (per-version
register tables with counts and read ports, instruction pages, "Flow Control Limitations",
"Instruction Modifiers", "Source Register Modifiers", dcl pages) and Wine's d3dx9/d3dcompiler
asm tests (failure_test: which operands each version refuses). vs_2_x/ps_2_x are checked against
the largest 2_x caps (D3DVS20_MAX_* / D3DPS20_MAX_*), which is what d3d9emu reports.

Rules not enforced (noted so nobody relies on them): reads of never-written temporaries
(the Windows validator's X5204), ps_1_x texture dependency-chain limits.
"""
from dataclasses import dataclass

from .._ffi import lib
from ..hresult import D3DError
from . import opcodes
from .decode import decode
from .names import reg_name

R = lib


# Constant register files (D3D9 "Registers" pages of vs_2_0 ... ps_3_0): hardware vertex
# processing 256 float (the D3D9 minimum for vs_2_0 and later, what d3d9emu reports), 16 int,
# 16 bool; software vertex processing the vs_2_sw / vs_3_sw files, 8192 / 2048 / 2048; pixel
# shaders (ps_3_0, the largest) 224 / 16 / 16.
VS_HW_FLOAT, VS_HW_INT, VS_HW_BOOL = 256, 16, 16
VS_SW_FLOAT, VS_SW_INT, VS_SW_BOOL = 8192, 2048, 2048
PS_FLOAT, PS_INT, PS_BOOL = 224, 16, 16


@dataclass(frozen=True)
class Limits:
    """Device-dependent limits: the vertex shader constant files of hardware vertex processing
    (the default) or, ``Limits.software()``, of software vertex processing."""
    vs_float_consts: int = VS_HW_FLOAT
    vs_int_consts: int = VS_HW_INT
    vs_bool_consts: int = VS_HW_BOOL

    @classmethod
    def software(cls):
        return cls(VS_SW_FLOAT, VS_SW_INT, VS_SW_BOOL)


def load(data, limits=None, allow_textures=False):
    """Decode and validate a token stream: the Program, or D3DError."""
    program = decode(data)
    validate(program, limits, allow_textures)
    return program


def _err(ins, rule):
    if ins is None:
        return D3DError(R.D3DERR_INVALIDCALL, "shader bytecode: %s" % rule)
    return D3DError(R.D3DERR_INVALIDCALL, "shader bytecode, token %d (%s): %s" % (ins.offset, ins.name, rule))


# access flags for register tables
RD, WR, RW = 1, 2, 3


def register_table(v, limits):
    """{reg_type: (count, access)} for a version."""
    t = {}
    key = (v.major, v.minor)
    if v.is_vs:
        t[R.D3DSPR_TEMP] = (12 if key < (2, 1) else 32, RW)
        t[R.D3DSPR_INPUT] = (16, RD)
        t[R.D3DSPR_CONST] = (limits.vs_float_consts, RD)
        t[R.D3DSPR_ADDR] = (1, WR)
        if key < (3, 0):
            t[R.D3DSPR_RASTOUT] = (3, WR)
            t[R.D3DSPR_ATTROUT] = (2, WR)
            t[R.D3DSPR_TEXCRDOUT] = (8, WR)
        else:
            t[R.D3DSPR_OUTPUT] = (12, WR)
            t[R.D3DSPR_SAMPLER] = (4, RD)
        if key >= (2, 0):
            t[R.D3DSPR_CONSTINT] = (limits.vs_int_consts, RD)
            t[R.D3DSPR_CONSTBOOL] = (limits.vs_bool_consts, RD)
            t[R.D3DSPR_LOOP] = (1, RD)
            t[R.D3DSPR_LABEL] = (2048 if key >= (3, 0) else 16, RD)
        if key >= (2, 1):
            t[R.D3DSPR_PREDICATE] = (1, RW)
    else:
        if key < (1, 4):
            t[R.D3DSPR_TEMP] = (2, RW)
            t[R.D3DSPR_TEXTURE] = (4, RW)
        elif key == (1, 4):
            t[R.D3DSPR_TEMP] = (6, RW)
            t[R.D3DSPR_TEXTURE] = (6, RD)
        else:
            t[R.D3DSPR_TEMP] = (12 if key == (2, 0) else 32, RW)
        if key < (3, 0):
            t[R.D3DSPR_INPUT] = (2, RD)
            t[R.D3DSPR_CONST] = (8 if key < (2, 0) else 32, RD)
        else:
            t[R.D3DSPR_INPUT] = (10, RD)
            t[R.D3DSPR_CONST] = (PS_FLOAT, RD)
            t[R.D3DSPR_MISCTYPE] = (2, RD)
            t[R.D3DSPR_LOOP] = (1, RD)
        if key >= (2, 0):
            if key < (3, 0):
                t[R.D3DSPR_TEXTURE] = (8, RD)
            t[R.D3DSPR_SAMPLER] = (16, RD)
            t[R.D3DSPR_COLOROUT] = (4, WR)
            t[R.D3DSPR_DEPTHOUT] = (1, WR)
        if key >= (2, 1):
            t[R.D3DSPR_CONSTINT] = (PS_INT, RD)
            t[R.D3DSPR_CONSTBOOL] = (PS_BOOL, RD)
            t[R.D3DSPR_PREDICATE] = (1, RW)
            t[R.D3DSPR_LABEL] = (2048 if key >= (3, 0) else 16, RD)
    return t


def slot_limits(v):
    """(total, arithmetic, texture) instruction-slot limits; None = not separately limited."""
    key = (v.major, v.minor)
    if v.is_vs:
        return {(1, 1): (128, None, None), (2, 0): (256, None, None), (2, 1): (256, None, None)}.get(
            key, (R.D3DMAX30SHADERINSTRUCTIONS, None, None))
    if key < (1, 4):
        return (12, 8, 4)
    if key == (1, 4):
        return (14, 8, 6)  # per phase
    if key == (2, 0):
        return (96, 64, 32)
    if key == (2, 1):
        return (R.D3DPS20_MAX_NUMINSTRUCTIONSLOTS, None, None)
    return (R.D3DMAX30SHADERINSTRUCTIONS, None, None)


ALLOWED_SRC_MODS_PS1 = {R.D3DSPSM_NONE, R.D3DSPSM_NEG, R.D3DSPSM_BIAS, R.D3DSPSM_BIASNEG, R.D3DSPSM_SIGN,
                        R.D3DSPSM_SIGNNEG, R.D3DSPSM_COMP}
PS20_SWIZZLES = {(0, 1, 2, 3), (1, 2, 0, 3), (2, 0, 1, 3), (3, 2, 1, 0),
                 (0, 0, 0, 0), (1, 1, 1, 1), (2, 2, 2, 2), (3, 3, 3, 3)}
SCALAR_SRC_OPS = {R.D3DSIO_RCP, R.D3DSIO_RSQ, R.D3DSIO_EXP, R.D3DSIO_LOG, R.D3DSIO_EXPP, R.D3DSIO_LOGP}
MATRIX_OPS = {R.D3DSIO_M4x4: (4, 0xF), R.D3DSIO_M4x3: (3, 0x7), R.D3DSIO_M3x4: (4, 0xF),
              R.D3DSIO_M3x3: (3, 0x7), R.D3DSIO_M3x2: (2, 0x3)}
FLOW_OPEN = {R.D3DSIO_IF: "if", R.D3DSIO_IFC: "if", R.D3DSIO_REP: "rep", R.D3DSIO_LOOP: "loop"}
LOOP_MAX_NEST = 4
IF_MAX_NEST = 24  # D3DVS20_MAX_DYNAMICFLOWCONTROLDEPTH; static if nesting is 24 in every version


def _call_nesting(v):
    if v.is_vs and (v.major, v.minor) == (2, 0):
        return R.D3DVS20_MIN_STATICFLOWCONTROLDEPTH  # vs_2_0: one level of subroutine calls
    return R.D3DVS20_MAX_STATICFLOWCONTROLDEPTH if v.major == 2 else 4


# the sampling instructions the reference device runs (d3d9emu/ref/shader.py); the other
# ps_1_x texture instructions (texbem, texreg2ar, texm3x3tex, ...) are refused at creation
SAMPLING_RUN = frozenset((R.D3DSIO_TEX, R.D3DSIO_TEXLDL, R.D3DSIO_TEXLDD, R.D3DSIO_DSX, R.D3DSIO_DSY))


def validate(program, limits=None, allow_textures=False):
    _Validator(program, limits or Limits(), allow_textures).run()


class _Validator:
    def __init__(self, program, limits, allow_textures):
        self.p = program
        self.v = program.version
        self.limits = limits
        self.allow_textures = allow_textures
        self.regs = register_table(self.v, limits)
        self.asm_mode = False

    # --- helpers -------------------------------------------------------------------------------
    def name(self, reg_type, index):
        return reg_name(self.v, reg_type, index)

    def check_reg(self, ins, reg_type, index, access, what, relative=False):
        rule = self.regs.get(reg_type)
        if rule is None or not rule[1] & access:
            kind = "written" if access == WR else "read"
            raise _err(ins, "%s: register %s cannot be %s in %s" % (what, self.name(reg_type, index), kind, self.v))
        if index >= rule[0]:
            raise _err(ins, "%s: register %s is out of range (%s has %d)" % (
                what, self.name(reg_type, index), self.v, rule[0]))

    def check_rel(self, ins, operand, what, is_dst=False):
        rel = operand.rel
        if rel is None:
            return
        v = self.v
        t = operand.reg_type
        if rel.is_loop:
            ok = (t == R.D3DSPR_CONST and v.at_least(2, 0)) or (
                t == R.D3DSPR_INPUT and v.at_least(3, 0)) or (t == R.D3DSPR_OUTPUT and v.is_vs and v.at_least(3, 0))
            if not ok:
                raise _err(ins, "%s: %s cannot be indexed by aL in %s" % (what, self.name(t, operand.index), v))
            if rel.swizzle != (0, 1, 2, 3) or rel.index != 0:
                raise _err(ins, "%s: aL is a scalar register; it takes no swizzle" % what)
            if self.loop_depth == 0:
                raise _err(ins, "%s: aL is used outside a loop/endloop block" % what)
        else:
            if not v.is_vs:
                raise _err(ins, "%s: pixel shaders have no a0 register" % what)
            ok = t == R.D3DSPR_CONST or (v.at_least(3, 0) and t in (R.D3DSPR_INPUT, R.D3DSPR_OUTPUT))
            if not ok or (is_dst and not v.at_least(3, 0)):
                raise _err(ins, "%s: %s cannot be indexed by a0 in %s" % (what, self.name(t, operand.index), v))
            if rel.index != 0:
                raise _err(ins, "%s: the address register is a0" % what)
            if len(set(rel.swizzle)) != 1 and not self.asm_mode:
                raise _err(ins, "%s: relative addressing takes one component of a0 (a0.x, a0.y, ...)" % what)
            if v.major < 2 and rel.component != 0:
                raise _err(ins, "%s: vs_1_1 relative addressing uses a0.x only" % what)

    def check_dst_mods(self, ins, d, what):
        v = self.v
        if d.saturate and v.is_vs and not v.at_least(3, 0):
            raise _err(ins, "%s: _sat needs vs_3_0 in a vertex shader" % what)
        if d.partial_precision and (v.is_vs or v.major < 2):
            raise _err(ins, "%s: _pp exists only in ps_2_0 and later" % what)
        if d.centroid and ins.opcode != R.D3DSIO_DCL:
            raise _err(ins, "%s: _centroid is allowed only on dcl" % what)
        if d.shift:
            if v.is_vs or v.major >= 2:
                raise _err(ins, "%s: shift modifiers (_x2, _d2 ...) exist only in ps_1_x" % what)
            # Windows' assembler takes all six in ps_1_1..1_3 too (Wine asm tests: mov_d8, texdp3tex_x8)
            if d.shift not in (1, 2, 3, -1, -2, -3):
                raise _err(ins, "%s: shift %d is not allowed in %s" % (what, d.shift, v))

    def check_src_mod(self, ins, s, what, allow_not=False):
        v = self.v
        m = s.modifier
        if m == R.D3DSPSM_NONE:
            return
        if m == R.D3DSPSM_NOT:
            if not allow_not:
                raise _err(ins, "%s: ! applies only to a boolean or predicate condition" % what)
            return
        if v.is_vs or v.major >= 2:
            ok = {R.D3DSPSM_NEG} | ({R.D3DSPSM_ABS, R.D3DSPSM_ABSNEG} if v.at_least(3, 0) else set())
        else:
            # _x2 also assembles in ps_1_3 on Windows (Wine asm tests: -r1_x2)
            ok = set(ALLOWED_SRC_MODS_PS1) | {R.D3DSPSM_X2, R.D3DSPSM_X2NEG}
            if (v.major, v.minor) == (1, 4):
                if ins.opcode == R.D3DSIO_TEX or ins.opcode == R.D3DSIO_TEXCOORD:
                    ok |= {R.D3DSPSM_DZ, R.D3DSPSM_DW}
        if m not in ok:
            raise _err(ins, "%s: source modifier %d is not allowed here in %s" % (what, m >> 24, v))

    def check_swizzle(self, ins, s, what):
        v = self.v
        if v.is_ps and v.major == 1:
            if s.swizzle != (0, 1, 2, 3) and not s.is_replicate:
                if not ((v.major, v.minor) == (1, 4) and ins.opcode in (R.D3DSIO_TEX, R.D3DSIO_TEXCOORD)
                        and s.swizzle in ((0, 1, 2, 2), (0, 1, 3, 3))):
                    raise _err(ins, "%s: ps_1_x sources take only a replicate swizzle (.r .g .b .a)" % what)
        elif v.is_ps and (v.major, v.minor) == (2, 0) and s.swizzle not in PS20_SWIZZLES:
            raise _err(ins, "%s: ps_2_0 has no arbitrary swizzle (allowed: .xyzw .yzxw .zxyw .wzyx and "
                            "replicates)" % what)

    # --- the walk ------------------------------------------------------------------------------
    def run(self):
        v = self.v
        p = self.p
        self.loop_depth = 0
        self.stack = []  # open blocks: [kind, ins, saw_else]
        self.declared = {}  # (type, index) -> mask bits taken
        self.semantics = {}
        self.defined_int = {}
        self.function_labels = []  # label per function (None for main)
        self.calls = {}  # function key -> set of called labels
        self.current = None  # None = main
        self.calls[None] = set()
        self.in_main = True
        self.main_closed = False
        self.function_open = False
        self.phase_seen = False
        seen_code = False
        counts = {"total": 0, "arith": 0, "tex": 0}
        phase_seen = False
        ps1_arith_seen = False
        prev = None
        for ins in p.instructions:
            op = ins.opcode
            info = opcodes.lookup(op, v) if op != R.D3DSIO_PHASE else None
            if info is not None and info.samples and not self.allow_textures and op not in SAMPLING_RUN:
                raise _err(ins, "texture sampling (%s) is not supported yet: of the sampling instructions "
                                "d3d9emu runs tex, texld, texldp, texldb, texldl, texldd, dsx and dsy" % ins.name)
            if op not in (R.D3DSIO_LABEL, R.D3DSIO_DCL, R.D3DSIO_DEF, R.D3DSIO_DEFI, R.D3DSIO_DEFB):
                if self.current is None and self.main_closed:
                    raise _err(ins, "code after the main program's ret must start with a label")
                if self.current is not None and not self.function_open:
                    raise _err(ins, "code after subroutine l%d's ret must start with a label" % self.current)
            if op == R.D3DSIO_DCL:
                if seen_code:
                    raise _err(ins, "dcl must come before the first instruction")
                self.check_dcl(ins)
                continue
            if op in (R.D3DSIO_DEF, R.D3DSIO_DEFI, R.D3DSIO_DEFB):
                if v.major == 1 and v.is_ps and seen_code:
                    raise _err(ins, "def must come before the first instruction in ps_1_x")
                self.check_def(ins)
                continue
            if op == R.D3DSIO_PHASE:
                if phase_seen:
                    raise _err(ins, "ps_1_4 allows one phase instruction")
                phase_seen = True
                self.phase_seen = True
                ps1_arith_seen = False
                counts = {"total": 0, "arith": 0, "tex": 0}
                seen_code = True
                continue
            seen_code = True
            self.check_instruction(ins, info, prev)
            # ps_1_x: texture-address instructions come before arithmetic ones (per phase in 1_4)
            if v.is_ps and v.major == 1:
                if info.kind == "tex":
                    if ps1_arith_seen:
                        raise _err(ins, "ps_1_x texture instructions must come before arithmetic instructions")
                elif op != R.D3DSIO_NOP:
                    ps1_arith_seen = True
            if not ins.coissue:
                counts["total"] += info.slots
                counts["tex" if info.kind == "tex" else "arith"] += info.slots
            self.check_counts(ins, counts)
            prev = ins
        if self.stack:
            kind, ins, _ = self.stack[-1]
            raise _err(ins, "%s is never closed (missing end%s)" % (kind, kind))
        self.check_calls()

    def check_counts(self, ins, counts):
        total, arith, tex = slot_limits(self.v)
        if counts["total"] > total:
            raise _err(ins, "too many instruction slots (%d, %s allows %d)" % (counts["total"], self.v, total))
        if arith is not None and counts["arith"] > arith:
            raise _err(ins, "too many arithmetic instruction slots (%d, %s allows %d)" % (
                counts["arith"], self.v, arith))
        if tex is not None and counts["tex"] > tex:
            raise _err(ins, "too many texture instruction slots (%d, %s allows %d)" % (counts["tex"], self.v, tex))

    def check_dcl(self, ins):
        v = self.v
        dcl = ins.dcl
        d = dcl.dst
        t = d.reg_type
        what = "dcl"
        if d.rel is not None or d.shift or d.saturate:
            raise _err(ins, "dcl takes no relative addressing, shift or _sat")
        if v.is_vs and (d.partial_precision or d.centroid):
            raise _err(ins, "vertex shader dcl takes no _pp or _centroid")
        if v.is_ps and v.major < 2:
            raise _err(ins, "ps_1_x has no dcl")
        if d.write_mask == 0:
            raise _err(ins, "dcl with an empty write mask")
        if t == R.D3DSPR_SAMPLER:
            self.check_reg(ins, t, d.index, RD, what)
            if dcl.texture_type not in (R.D3DSTT_2D, R.D3DSTT_CUBE, R.D3DSTT_VOLUME):
                raise _err(ins, "dcl of %s: the sampler type must be 2d, cube or volume" % self.name(t, d.index))
            if d.write_mask != 0xF:
                raise _err(ins, "dcl of a sampler takes no write mask")
            key = (t, d.index)
            if key in self.declared:
                raise _err(ins, "%s is declared twice" % self.name(t, d.index))
            self.declared[key] = 0xF
            return
        allowed = {R.D3DSPR_INPUT}
        if v.is_vs and v.at_least(3, 0):
            allowed.add(R.D3DSPR_OUTPUT)
        if v.is_ps and v.major == 2:
            allowed.add(R.D3DSPR_TEXTURE)
        if v.is_ps and v.at_least(3, 0):
            allowed.add(R.D3DSPR_MISCTYPE)
        if t not in allowed:
            raise _err(ins, "%s cannot be declared in %s" % (self.name(t, d.index), v))
        count = self.regs[t][0]
        if d.index >= count:
            raise _err(ins, "dcl of %s: out of range (%s has %d)" % (self.name(t, d.index), v, count))
        if v.is_ps and v.major == 2 and (dcl.usage or dcl.usage_index):
            raise _err(ins, "ps_2_0/ps_2_x inputs are declared without a semantic (dcl v0, dcl t0)")
        if v.is_ps and t == R.D3DSPR_MISCTYPE and (dcl.usage or dcl.usage_index):
            raise _err(ins, "vPos and vFace are declared without a semantic")
        if v.is_ps and v.at_least(3, 0) and t == R.D3DSPR_INPUT and dcl.usage == R.D3DDECLUSAGE_POSITIONT:
            raise _err(ins, "ps_3_0 inputs cannot have the positiont semantic")
        if v.is_ps and v.at_least(3, 0) and t == R.D3DSPR_INPUT and dcl.usage == R.D3DDECLUSAGE_POSITION \
                and dcl.usage_index == 0:
            # Wine visual.c test_position_index: CreatePixelShader refuses dcl_position0 on
            # Windows (position1 and up are ordinary inputs; the pixel position is vPos)
            raise _err(ins, "ps_3_0 inputs cannot have the position0 semantic (use vPos)")
        key = (t, d.index)
        taken = self.declared.get(key, 0)
        if taken & d.write_mask:
            raise _err(ins, "%s is declared twice (overlapping components)" % self.name(t, d.index))
        if taken and not (v.at_least(3, 0) and t in (R.D3DSPR_OUTPUT, R.D3DSPR_INPUT)):
            raise _err(ins, "%s is declared twice" % self.name(t, d.index))
        self.declared[key] = taken | d.write_mask
        if (v.is_vs or v.at_least(3, 0)) and t in (R.D3DSPR_INPUT, R.D3DSPR_OUTPUT):
            sem = (t, dcl.usage, dcl.usage_index)
            if sem in self.semantics:
                raise _err(ins, "semantic %s%d is declared twice" % (
                    _usage_name(dcl.usage), dcl.usage_index))
            self.semantics[sem] = key

    def check_def(self, ins):
        d = ins.dst
        t = {R.D3DSIO_DEF: R.D3DSPR_CONST, R.D3DSIO_DEFI: R.D3DSPR_CONSTINT, R.D3DSIO_DEFB: R.D3DSPR_CONSTBOOL}[
            ins.opcode]
        if d.reg_type != t:
            raise _err(ins, "%s defines %s registers, not %s" % (ins.name, self.name(t, 0)[0], self.name(
                d.reg_type, d.index)))
        if ins.predicate is not None:
            raise _err(ins, "%s cannot be predicated" % ins.name)
        if d.rel is not None or d.shift or d.saturate or d.partial_precision or d.centroid or d.write_mask != 0xF:
            raise _err(ins, "%s takes a plain register (full mask, no modifiers)" % ins.name)
        self.check_reg(ins, t, d.index, RD, ins.name)
        if ins.opcode == R.D3DSIO_DEFI:
            self.defined_int[d.index] = ins.values

    def check_instruction(self, ins, info, prev):
        v = self.v
        op = ins.opcode
        if ins.predicate is not None:
            if not v.at_least(2, 1):
                raise _err(ins, "predication needs vs_2_x/ps_2_x or 3_0")
            if info.kind == "flow":
                raise _err(ins, "flow-control instructions cannot be predicated")
            pr = ins.predicate
            if pr.reg_type != R.D3DSPR_PREDICATE or pr.index != 0 or pr.rel is not None:
                raise _err(ins, "the predicate must be p0")
            if pr.modifier not in (R.D3DSPSM_NONE, R.D3DSPSM_NOT):
                raise _err(ins, "the predicate takes only the ! modifier")
        if ins.coissue:
            if prev is None or prev.coissue or info.kind != "arith":
                raise _err(ins, "a co-issued (+) instruction must pair with the arithmetic instruction before it")
            if prev.dst is None or ins.dst is None or prev.dst.write_mask & ins.dst.write_mask or \
                    0x8 not in (prev.dst.write_mask, ins.dst.write_mask):
                raise _err(ins, "co-issued instructions split the work into .rgb and .a")
        if info.kind == "flow":
            self.check_flow(ins)
            return
        d = ins.dst
        if d is not None:
            self.check_dst(ins, info, d)
        nsrc = len(ins.srcs)
        reads = {}
        for k, s in enumerate(ins.srcs):
            what = "source %d" % k
            if op == R.D3DSIO_TEX and v.major >= 2 and k == 1 or op in (R.D3DSIO_TEXLDL, R.D3DSIO_TEXLDD) and k == 1:
                if s.reg_type != R.D3DSPR_SAMPLER:
                    raise _err(ins, "%s: the sampler operand must be an s# register" % what)
                if (R.D3DSPR_SAMPLER, s.index) not in self.declared:
                    self.check_reg(ins, s.reg_type, s.index, RD, what)
                    raise _err(ins, "%s: %s is not declared (dcl_2d, dcl_cube or dcl_volume)" % (
                        what, self.name(s.reg_type, s.index)))
            self.check_src(ins, s, what)
            if op == R.D3DSIO_SINCOS and k > 0:
                continue  # the D3DSINCOSCONST operands of the 2_x macro (fxc emits two c# there)
            if s.rel is None or s.reg_type == R.D3DSPR_CONST:
                reads.setdefault(s.reg_type, set()).add((s.index, s.rel))
        self.check_read_ports(ins, reads)
        self.check_specific(ins, info, nsrc)

    def check_dst(self, ins, info, d):
        v = self.v
        op = ins.opcode
        what = "destination"
        if d.write_mask == 0:
            raise _err(ins, "destination: the write mask is empty")
        self.check_rel(ins, d, what, is_dst=True)
        t = d.reg_type
        if op == R.D3DSIO_TEXKILL:
            ok = {R.D3DSPR_TEXTURE} if v.major == 1 and (v.major, v.minor) < (1, 4) else (
                {R.D3DSPR_TEMP, R.D3DSPR_TEXTURE} if v.major < 3 else {R.D3DSPR_TEMP, R.D3DSPR_INPUT})
            if t not in ok:
                raise _err(ins, "texkill takes %s, not %s" % (
                    " or ".join(sorted(self.name(x, 0)[0] + "#" for x in ok)), self.name(t, d.index)))
            self.check_reg(ins, t, d.index, RD, what)
            self.check_input_declared(ins, t, d.index, what)
            return
        if op == R.D3DSIO_SETP:
            if t != R.D3DSPR_PREDICATE:
                raise _err(ins, "setp writes p0")
        elif t == R.D3DSPR_PREDICATE:
            raise _err(ins, "p0 is written only by setp")
        if op == R.D3DSIO_MOVA:
            if t != R.D3DSPR_ADDR:
                raise _err(ins, "mova writes a0")
        elif t == R.D3DSPR_ADDR and v.is_vs:
            if v.at_least(2, 0):
                raise _err(ins, "a0 is written by mova in vs_2_0 and later")
            if op != R.D3DSIO_MOV or d.write_mask != 0x1:
                raise _err(ins, "vs_1_1 writes a0 with mov a0.x")
        if v.is_ps and v.major == 1 and info.kind == "tex":
            want = R.D3DSPR_TEMP if (v.major, v.minor) == (1, 4) else R.D3DSPR_TEXTURE
            if t != want:
                raise _err(ins, "%s writes %s registers in %s" % (ins.name, self.name(want, 0)[0] + "#", v))
        self.check_reg(ins, t, d.index, WR, what)
        if v.is_vs and v.at_least(3, 0) and t == R.D3DSPR_OUTPUT and d.rel is None:
            if (t, d.index) not in self.declared:
                raise _err(ins, "%s is written but not declared (vs_3_0 outputs need dcl)" % self.name(t, d.index))
        self.check_dst_mods(ins, d, what)
        if v.is_ps and (v.major, v.minor) < (1, 4) and d.write_mask not in (0xF, 0x7, 0x8):
            raise _err(ins, "ps_1_1-ps_1_3 write masks are .rgba, .rgb or .a")

    def check_input_declared(self, ins, t, index, what):
        v = self.v
        need = (v.is_vs and t == R.D3DSPR_INPUT) or (v.is_ps and v.major >= 2 and t in (
            R.D3DSPR_INPUT, R.D3DSPR_TEXTURE, R.D3DSPR_MISCTYPE))
        if need and (t, index) not in self.declared:
            raise _err(ins, "%s: %s is read but not declared (dcl)" % (what, self.name(t, index)))

    def check_src(self, ins, s, what, allow_not=False):
        v = self.v
        self.check_rel(ins, s, what)
        t = s.reg_type
        if t == R.D3DSPR_LABEL or t == R.D3DSPR_SAMPLER and ins.opcode not in (
                R.D3DSIO_TEX, R.D3DSIO_TEXLDL, R.D3DSIO_TEXLDD):
            raise _err(ins, "%s: %s is not a value" % (what, self.name(t, s.index)))
        if t == R.D3DSPR_ADDR and v.is_vs:
            raise _err(ins, "%s: a0 is read only through relative addressing" % what)
        if t == R.D3DSPR_LOOP:
            raise _err(ins, "%s: aL is read only through relative addressing" % what)
        if t in (R.D3DSPR_CONSTBOOL, R.D3DSPR_CONSTINT) and ins.opcode not in (
                R.D3DSIO_IF, R.D3DSIO_CALLNZ, R.D3DSIO_REP, R.D3DSIO_LOOP):
            raise _err(ins, "%s: %s is read only by flow control" % (what, self.name(t, s.index)))
        if t == R.D3DSPR_PREDICATE and ins.opcode not in (R.D3DSIO_IF, R.D3DSIO_CALLNZ, R.D3DSIO_BREAKP):
            raise _err(ins, "%s: p0 is read only as a predicate or by if/callnz/breakp" % what)
        if t == R.D3DSPR_TEXTURE and v.is_ps and v.major == 1 and (v.major, v.minor) == (1, 4) and \
                ins.opcode not in (R.D3DSIO_TEX, R.D3DSIO_TEXCOORD):
            raise _err(ins, "%s: ps_1_4 reads t# only in texld/texcrd" % what)
        self.check_reg(ins, t, s.index, RD, what, relative=s.rel is not None)
        if s.rel is None:
            self.check_input_declared(ins, t, s.index, what)
        self.check_src_mod(ins, s, what, allow_not)
        self.check_swizzle(ins, s, what)

    def check_read_ports(self, ins, reads):
        v = self.v
        if v.at_least(3, 0):
            return
        if v.is_vs:
            ports = {R.D3DSPR_CONST: 1, R.D3DSPR_INPUT: 1}
        else:
            ports = {R.D3DSPR_CONST: 2}
        for t, n in ports.items():
            regs = reads.get(t, ())
            if len(regs) > n:
                raise _err(ins, "reads %d different %s registers; %s has %d read port%s for them" % (
                    len(regs), self.name(t, 0)[0] + "#", v, n, "s" if n > 1 else ""))

    def check_specific(self, ins, info, nsrc):
        v = self.v
        op = ins.opcode
        d = ins.dst
        srcs = ins.srcs
        if op in SCALAR_SRC_OPS and not srcs[0].is_replicate:
            raise _err(ins, "source 0 of %s needs a replicate swizzle (.x, .y, .z or .w)" % ins.name)
        if op == R.D3DSIO_POW and not (srcs[0].is_replicate and srcs[1].is_replicate):
            raise _err(ins, "pow sources need replicate swizzles")
        if op == R.D3DSIO_DP2ADD and not srcs[2].is_replicate:
            raise _err(ins, "dp2add source 2 needs a replicate swizzle")
        if op == R.D3DSIO_SINCOS:
            if d.write_mask not in (1, 2, 3):
                raise _err(ins, "sincos writes .x, .y or .xy")
            if d.reg_type != R.D3DSPR_TEMP:
                raise _err(ins, "sincos writes a temporary register")
            if nsrc == 3:
                for k in (1, 2):
                    if srcs[k].reg_type != R.D3DSPR_CONST:
                        raise _err(ins, "sincos source %d must be a constant (D3DSINCOSCONST%d)" % (k, k))
            if not srcs[0].is_replicate:
                raise _err(ins, "sincos source 0 needs a replicate swizzle")
        if op == R.D3DSIO_CRS:
            if d.write_mask & 0x8:
                raise _err(ins, "crs writes only x, y and z")
            if any(s.reg == d.reg for s in srcs):
                raise _err(ins, "crs: the destination cannot be a source register")
        if op in MATRIX_OPS:
            rows, mask = MATRIX_OPS[op]
            if d.write_mask != mask:
                raise _err(ins, "%s writes %s" % (ins.name, "." + "xyzw"[:bin(mask).count("1")]))
            m = srcs[1]
            if m.swizzle != (0, 1, 2, 3) or m.modifier:
                raise _err(ins, "%s: the matrix operand takes no swizzle or modifier" % ins.name)
            if m.rel is None:
                count = self.regs[m.reg_type][0]
                if m.index + rows > count:
                    raise _err(ins, "%s: the matrix %s..%s runs past the register file" % (
                        ins.name, self.name(m.reg_type, m.index), self.name(m.reg_type, m.index + rows - 1)))
            if d.reg_type == srcs[0].reg_type and d.index == srcs[0].index or (
                    d.reg_type == m.reg_type and m.index <= d.index < m.index + rows):
                raise _err(ins, "%s: the destination cannot be a source register" % ins.name)
        if v.is_ps and (v.major, v.minor) == (1, 4) and op in (R.D3DSIO_TEX, R.D3DSIO_TEXCOORD):
            s = srcs[0]
            if s.reg_type != R.D3DSPR_TEXTURE and not (
                    op == R.D3DSIO_TEX and s.reg_type == R.D3DSPR_TEMP and self.phase_seen):
                raise _err(ins, "%s reads a texture coordinate t# (or, after phase, a temporary r#)" % ins.name)
        if op == R.D3DSIO_TEX and v.major >= 2:
            if d.reg_type != R.D3DSPR_TEMP:
                raise _err(ins, "texld writes a temporary register")

    # --- flow control ----------------------------------------------------------------------------
    def check_flow(self, ins):
        v = self.v
        op = ins.opcode
        srcs = ins.srcs
        loops = sum(1 for b in self.stack if b[0] in ("rep", "loop"))
        ifs = sum(1 for b in self.stack if b[0] == "if")
        if op == R.D3DSIO_LABEL:
            lab = srcs[0]
            self.check_label_operand(ins, lab)
            if self.in_main and not self.main_closed:
                raise _err(ins, "the main program must end with ret before the first label")
            if self.stack:
                raise _err(ins, "label inside an open flow-control block")
            if lab.index in self.function_labels:
                raise _err(ins, "label l%d is defined twice" % lab.index)
            self.function_labels.append(lab.index)
            self.current = lab.index
            self.calls[lab.index] = set()
            self.in_main = False
            self.function_open = True
            return
        if op == R.D3DSIO_RET:
            if self.stack:
                raise _err(ins, "ret inside an open %s block" % self.stack[-1][0])
            if self.in_main:
                self.main_closed = True
            else:
                if not self.function_open:
                    raise _err(ins, "a second ret in subroutine l%d" % self.current)
                self.function_open = False
            return
        if op in (R.D3DSIO_CALL, R.D3DSIO_CALLNZ):
            self.check_label_operand(ins, srcs[0])
            if op == R.D3DSIO_CALLNZ:
                self.check_condition(ins, srcs[1], "callnz condition")
            self.calls[self.current].add(srcs[0].index)
            return
        if op == R.D3DSIO_IF:
            self.check_condition(ins, srcs[0], "if condition")
            self.push(ins, "if", ifs, IF_MAX_NEST)
            return
        if op == R.D3DSIO_IFC:
            self.check_compare_sources(ins)
            self.push(ins, "if", ifs, IF_MAX_NEST)
            return
        if op == R.D3DSIO_ELSE:
            if not self.stack or self.stack[-1][0] != "if":
                raise _err(ins, "else without if")
            if self.stack[-1][2]:
                raise _err(ins, "a second else for one if")
            self.stack[-1][2] = True
            return
        if op == R.D3DSIO_ENDIF:
            if not self.stack or self.stack[-1][0] != "if":
                raise _err(ins, "endif without if")
            self.stack.pop()
            return
        if op == R.D3DSIO_REP:
            s = srcs[0]
            if s.reg_type != R.D3DSPR_CONSTINT or s.modifier:
                raise _err(ins, "rep takes an integer constant i#")
            self.check_reg(ins, s.reg_type, s.index, RD, "rep count")
            self.check_loop_constant(ins, s.index)
            self.push(ins, "rep", loops, LOOP_MAX_NEST)
            return
        if op == R.D3DSIO_LOOP:
            a, i = srcs
            if a.reg_type != R.D3DSPR_LOOP or a.index != 0 or a.modifier or a.rel is not None:
                raise _err(ins, "loop takes aL as its first operand")
            if i.reg_type != R.D3DSPR_CONSTINT or i.modifier:
                raise _err(ins, "loop takes an integer constant i# as its second operand")
            self.check_reg(ins, i.reg_type, i.index, RD, "loop constant")
            self.check_loop_constant(ins, i.index)
            self.push(ins, "loop", loops, LOOP_MAX_NEST)
            self.loop_depth += 1
            return
        if op in (R.D3DSIO_ENDREP, R.D3DSIO_ENDLOOP):
            kind = "rep" if op == R.D3DSIO_ENDREP else "loop"
            if not self.stack or self.stack[-1][0] != kind:
                raise _err(ins, "end%s without %s" % (kind, kind))
            self.stack.pop()
            if kind == "loop":
                self.loop_depth -= 1
            return
        if op in (R.D3DSIO_BREAK, R.D3DSIO_BREAKC, R.D3DSIO_BREAKP):
            if not any(b[0] in ("rep", "loop") for b in self.stack):
                raise _err(ins, "%s outside rep/loop" % ins.name)
            if op == R.D3DSIO_BREAKC:
                self.check_compare_sources(ins)
            elif op == R.D3DSIO_BREAKP:
                s = srcs[0]
                if s.reg_type != R.D3DSPR_PREDICATE or s.index or not s.is_replicate or s.rel is not None or \
                        s.modifier not in (R.D3DSPSM_NONE, R.D3DSPSM_NOT):
                    raise _err(ins, "breakp takes one component of p0 (p0.x ...), optionally negated")
            return
        raise _err(ins, "unhandled flow-control instruction")  # pragma: no cover

    def push(self, ins, kind, depth, limit):
        if depth >= limit:
            raise _err(ins, "%s blocks nested deeper than %d" % (kind, limit))
        self.stack.append([kind, ins, False])

    def check_label_operand(self, ins, s):
        if s.reg_type != R.D3DSPR_LABEL or s.modifier or s.rel is not None:
            raise _err(ins, "%s takes a label l#" % ins.name)
        self.check_reg(ins, s.reg_type, s.index, RD, "label")

    def check_condition(self, ins, s, what):
        v = self.v
        if s.reg_type == R.D3DSPR_CONSTBOOL:
            if s.rel is not None or s.modifier not in (R.D3DSPSM_NONE, R.D3DSPSM_NOT):
                raise _err(ins, "%s: a boolean constant takes only the ! modifier" % what)
            self.check_reg(ins, s.reg_type, s.index, RD, what)
        elif s.reg_type == R.D3DSPR_PREDICATE:
            if not v.at_least(2, 1):
                raise _err(ins, "%s: p0 needs 2_x or 3_0" % what)
            if s.index or not s.is_replicate or s.rel is not None or s.modifier not in (
                    R.D3DSPSM_NONE, R.D3DSPSM_NOT):
                raise _err(ins, "%s: takes one component of p0 (p0.x ...), optionally negated" % what)
        else:
            raise _err(ins, "%s must be a boolean constant b# or p0" % what)

    def check_compare_sources(self, ins):
        for k, s in enumerate(ins.srcs):
            self.check_src(ins, s, "source %d" % k)
            if not s.is_replicate:
                raise _err(ins, "source %d of %s_%s needs a replicate swizzle" % (
                    k, ins.name, opcodes.COMPARISON_NAMES.get(ins.comparison, "?")))
        reads = {}
        for s in ins.srcs:
            reads.setdefault(s.reg_type, set()).add((s.index, s.rel))
        self.check_read_ports(ins, reads)

    def check_loop_constant(self, ins, index):
        vals = self.defined_int.get(index)
        if vals is None:
            return  # set at run time by SetVertexShaderConstantI: the executor clamps
        count, start, step = vals[0], vals[1], vals[2]
        if not 0 <= count <= 255:
            raise _err(ins, "i%d.x = %d: the iteration count must be 0..255" % (index, count))
        if ins.opcode == R.D3DSIO_LOOP and not (0 <= start <= 255 and -128 <= step <= 127):
            raise _err(ins, "i%d: loop start must be 0..255 and step -128..127 (got %d, %d)" % (index, start, step))

    def check_calls(self):
        for caller, targets in self.calls.items():
            for lab in targets:
                if lab not in self.calls:
                    raise _err(None, "call to l%d, which is never defined by a label" % lab)
        if not self.in_main and self.function_open:
            raise _err(None, "subroutine l%d does not end with ret" % self.current)
        limit = _call_nesting(self.v)
        depth_memo = {}

        def depth(fn, path):
            if fn in path:
                raise _err(None, "recursive call through l%d (D3D9 has no recursion)" % fn)
            if fn in depth_memo:
                return depth_memo[fn]
            d = 1 + max((depth(t, path | {fn}) for t in self.calls[fn]), default=0)
            depth_memo[fn] = d
            return d

        for t in self.calls[None]:
            if depth(t, frozenset()) > limit:
                raise _err(None, "subroutine calls nested deeper than %d in %s" % (limit, self.v))


def _usage_name(u):
    from .names import USAGE_NAMES
    return USAGE_NAMES.get(u, "usage%d" % u)
