"""IR -> D3D9 token stream (through d3d9emu.shader's Program model and encoder).

Registers: uniforms take c0.. in declaration order (only those used), literal constants follow
in `def` registers (scalars packed four to a register), inputs v#/t#, values temporaries r#
by a linear scan over their live ranges. Every instruction is made legal for its version:
at most one distinct c#, v# and t# register per instruction (the read-port limits of the D3D9
register tables), ps_2_0's swizzle set (identity, replicates, .yzxw, .zxyw, .wzyx), scalar ops
on replicate swizzles; sin/cos by range reduction and a polynomial (no sincos macro constants).
Uniform registers indexed at run time ('urel') are read as c[a0.k + n]: the index is loaded
into a component of a0 (mova; vs_1_1 mov, which floors: the index is integer-valued) right
before the instruction that reads it, the four components of a0 kept as a small cache; vs_1_1
has a0.x only, so each such read is first copied to a temporary.
"""
import math

import dataclasses

from .._ffi import lib
from ..shader.model import IDENTITY_SWIZZLE, Comment, Dcl, Dst, Instruction, Program, RelAddr, Src, Version
from ..shader.encode import encode
from .ir import Builder, Opnd, Ref, fuse_mad, live_code
from .lower import register_count

R = lib
PS20_SWIZZLES = {(0, 1, 2, 3), (1, 2, 0, 3), (2, 0, 1, 3), (3, 2, 1, 0)}

LIMITS = {  # temps, float constants, instruction slots (arithmetic for ps_2_0)
    "vs_1_1": (12, 96, 128), "vs_2_0": (12, 256, 256), "vs_2_a": (13, 256, 256), "vs_2_x": (12, 256, 256),
    "vs_3_0": (32, 256, 512), "ps_2_0": (12, 32, 64), "ps_2_a": (22, 32, 512), "ps_2_b": (32, 32, 512),
    "ps_2_x": (12, 32, 96), "ps_3_0": (32, 224, 512),
}
_OPC = {"mov": "MOV", "add": "ADD", "mul": "MUL", "mad": "MAD", "dp3": "DP3", "dp4": "DP4", "rcp": "RCP",
        "rsq": "RSQ", "exp": "EXP", "log": "LOG", "pow": "POW", "min": "MIN", "max": "MAX", "slt": "SLT",
        "sge": "SGE", "cmp": "CMP", "frc": "FRC", "abs": "ABS", "sat": "MOV", "mova": "MOVA"}
_SLOTS = {"pow": 3}
_USAGE = {"POSITION": "POSITION", "BLENDWEIGHT": "BLENDWEIGHT", "BLENDINDICES": "BLENDINDICES",
          "NORMAL": "NORMAL", "PSIZE": "PSIZE", "TEXCOORD": "TEXCOORD", "TANGENT": "TANGENT",
          "BINORMAL": "BINORMAL", "TESSFACTOR": "TESSFACTOR", "POSITIONT": "POSITIONT", "COLOR": "COLOR",
          "FOG": "FOG", "DEPTH": "DEPTH", "SAMPLE": "SAMPLE"}


MARKERS = ("if_b", "else_b", "endif_b", "rep_i", "endrep")
LEAVES = ("const", "uniform", "input", "urel")


class CodegenError(Exception):
    pass


def _split(sem):
    from .sema import split_semantic
    return split_semantic(sem)


class Generator:
    def __init__(self, lowerer, profile, diags, loc):
        self.lw = lowerer
        self.b = lowerer.b
        self.profile = profile
        self.stage, self.major, self.minor = lowerer.stage, lowerer.major, lowerer.minor
        self.version = Version(self.stage, self.major, 1 if profile.endswith(("_x", "_a", "_b")) else self.minor)
        self.diags = diags
        self.loc = loc
        self.out = []          # Instructions (without dcl/def)
        self.slots = 0
        self._scratch = []
        self.a0 = []           # [(key of the index operand, a0 component)], most recent last
        self.a0_pinned = set()

    # ---- main ------------------------------------------------------------------------------
    def run(self):
        b = self.b
        # sin/cos become polynomials before anything is placed
        outputs = [(sem, b.operand(refs)) for sem, refs, _ in self.lw.outputs]
        kills = [b.operand(k) for k in self.lw.kill]
        self.pending_roots = [o for _, o in outputs] + kills
        if b.optimize:
            fuse_mad(b.code, self.pending_roots)
        self.expand_trig()
        outputs = [(sem, self.remap_opnd(o)) for sem, o in outputs]
        kills = [self.remap_opnd(k) for k in kills]
        roots = [o.ins for _, o in outputs] + [k.ins for k in kills]
        roots += [i for i in b.code if i.op in MARKERS]
        code = live_code(b.code, roots)
        self.assign_uniforms(code)
        self.assign_consts(code, outputs, kills)
        self.assign_inputs(code)
        self.assign_outputs(outputs)
        self.emit_code(code, outputs, kills)
        return self.program()

    # ---- trig ------------------------------------------------------------------------------
    def expand_trig(self):
        """Rewrite 'sin'/'cos' as arithmetic: range reduction and a degree-13 polynomial. Up to
        four scalar sin/cos of one code region share one vector chain (sin(float4) is 13
        instructions, not 52; sincos of a scalar 13, not 26), placed in their region after
        all their arguments and before any use of them: placing a chain at its first use, as
        this did once, could put it inside a static branch that another use after the branch
        does not take."""
        b = self.b
        self.remap = {}
        code = list(b.code)
        pos = {id(ins): n for n, ins in enumerate(code)}
        first_use = {}
        for n, ins in enumerate(code):
            for a in ins.args:
                first_use.setdefault(id(a.ins), n)
            for r in ins.refs or ():
                first_use.setdefault(id(r.ins), n)
        end = len(code)
        for o in self.pending_roots:
            first_use.setdefault(id(o.ins), end)
        markers = [n for n, ins in enumerate(code) if ins.op in MARKERS]
        region, stack = {}, []
        for ins in code:
            if ins.op in ("if_b", "rep_i"):
                stack.append(id(ins))
            elif ins.op == "else_b":
                stack[-1] = id(ins)
            elif ins.op in ("endif_b", "endrep"):
                stack.pop()
            region[id(ins)] = tuple(stack)
        groups, open_group = [], {}      # group: [insertion index, members]
        for ins in code:
            if ins.op not in ("sin", "cos"):
                continue
            key = region[id(ins)]
            ready = max(pos[id(a.ins)] for a in ins.args) + 1
            g = open_group.get(key)
            if g is not None and len(g[1]) + ins.width <= 4:
                at = max(g[0], ready)
                lo = min(pos[id(m)] for m in g[1])
                # no member used before the chain (a use through other code comes before
                # `ready`; a direct use is the candidate itself)
                ok = all(first_use.get(id(m), end) >= at for m in g[1] + [ins])
                ok = ok and not any(a.ins is m for a in ins.args for m in g[1])
                ok = ok and not any(lo <= n < at for n in markers)
                if ok:
                    g[0] = at
                    g[1].append(ins)
                    continue
            g = open_group[key] = [pos[id(ins)], [ins]]
            groups.append(g)
        chains = {}
        C = b.const
        for at, g in groups:
            b.cse = {}          # a chain is placed with its group: never shared across code regions
            mark = len(b.code)
            x = [Ref(a.ins, c, a.neg) for m in g for a in m.args[:1] for c in a.swz]
            off = [0.5 if m.op == "sin" else 0.75 for m in g for _ in range(m.width)]
            u = b.op("frc", b.op("mad", x, C([1.0 / (2 * math.pi)]), C(off)))
            t = b.op("mad", u, C([2 * math.pi]), C([-math.pi]))
            t2 = b.op("mul", t, t)
            p = C([1.0 / 6227020800.0])
            for k in (-1.0 / 39916800.0, 1.0 / 362880.0, -1.0 / 5040.0, 1.0 / 120.0, -1.0 / 6.0, 1.0):
                p = b.op("mad", p, t2, C([k]))
            r = b.op("mul", p, t)
            chains.setdefault(at, []).extend(b.code[mark:])
            del b.code[mark:]
            k = 0
            for m in g:
                if m.width != 1:
                    raise AssertionError("sin/cos reach the code generator as scalars")
                self.remap[id(m)] = r[k]
                k += 1
        if not groups:
            return
        order = []
        for n, ins in enumerate(code):
            order.extend(chains.get(n, ()))
            order.append(ins)
        order.extend(chains.get(len(code), ()))
        b.code = order
        # the uses read the chains; a stable topological order keeps every chain in place
        self.rewrite_uses()

    def remap_ref(self, r):
        m = self.remap.get(id(r.ins)) if self.remap else None
        if m is None:
            return r
        from .ir import Ref
        return Ref(m.ins, m.comp, m.neg != r.neg)

    def remap_opnd(self, o):
        m = self.remap.get(id(o.ins)) if self.remap else None
        if m is None:
            return o
        return Opnd(m.ins, [m.comp] * len(o.swz), m.neg != o.neg)

    def rewrite_uses(self):
        for ins in self.b.code:
            ins.args = [self.remap_opnd(a) for a in ins.args]
            if ins.refs:
                ins.refs = [self.remap_ref(r) for r in ins.refs]
        # topological order (the replacement chains were appended at the end)
        order, seen = [], set()

        def visit(i):
            if id(i) in seen:
                return
            seen.add(id(i))
            for a in i.args:
                visit(a.ins)
            refs = i.refs or ()
            if i.op == "lphi":
                refs = refs[:i.n_first]      # the loop's back edge is defined later
            for r in refs:
                visit(r.ins)
            order.append(i)
        for i in list(self.b.code):
            visit(i)
        for n, i in enumerate(order):
            i.id = n
        self.b.code = order

    # ---- register assignment ---------------------------------------------------------------
    def assign_uniforms(self, code):
        used = {}
        flow_regs = {}
        for ins in code:
            if ins.op in ("uniform", "urel"):
                used[id(ins.param)] = ins.param
            elif ins.op in ("if_b", "rep_i"):
                flow_regs[id(ins.param)] = ins.param
        order = [p for p in self.lw.module.parameters if id(p) in used or id(p) in flow_regs]
        order += [p for p in list(used.values()) + list(flow_regs.values()) if p not in order]
        self.uniform_base = {}
        self.flow_base = {}
        self.uniform_list = []          # (parameter, register, count, D3DXRS_*)
        reg = nb = ni = 0
        rm = self.lw.row_major_default
        for p in order:
            if id(p) in flow_regs:
                if self.lw.flow_kind.get(id(p)) == "bool":
                    self.flow_base[id(p)] = nb
                    self.uniform_list.append((p, nb, 1, R.D3DXRS_BOOL))
                    nb += 1
                else:
                    self.flow_base[id(p)] = ni
                    self.uniform_list.append((p, ni, 1, R.D3DXRS_INT4))
                    ni += 1
                continue
            n = register_count(p.type, rm)
            self.uniform_base[id(p)] = reg
            self.uniform_list.append((p, reg, n, R.D3DXRS_FLOAT4))
            reg += n
        self.next_const = reg

    def assign_consts(self, code, outputs, kills):
        scalars, vectors = [], []
        seen = set()

        def note(ins):
            if ins.op != "const" or id(ins) in seen:
                return
            seen.add(id(ins))
            (scalars if ins.width == 1 else vectors).append(ins)
        for ins in code:
            note(ins)
            for a in ins.args:
                note(a.ins)
            for r in ins.refs or ():
                note(r.ins)
        self.const_loc = {}      # id(ins) -> (register, [component of each value component])
        self.defs = []
        reg = self.next_const
        # a vector of one value repeated (sin's polynomial over four lanes, clamp(x, -2, 2))
        # is a scalar read with a replicate swizzle, packed with the others
        replicated = [ins for ins in vectors if len(set(ins.values)) == 1]
        vectors = [ins for ins in vectors if len(set(ins.values)) > 1]
        by_values = {}
        for ins in vectors:
            key = tuple(ins.values)
            if key in by_values:
                self.const_loc[id(ins)] = by_values[key]
                continue
            vals = list(ins.values) + [0.0] * (4 - len(ins.values))
            self.defs.append((reg, vals))
            self.const_loc[id(ins)] = by_values[key] = (reg, list(range(ins.width)))
            reg += 1
        pool = {}
        fill = None
        for ins in scalars + replicated:
            v = ins.values[0]
            if v not in pool:
                if fill is None or len(fill) == 4:
                    fill = []
                    self.defs.append((reg, fill))
                    reg += 1
                fill.append(v)
                pool[v] = (self.defs[-1][0], len(fill) - 1)
            r, c = pool[v]
            self.const_loc[id(ins)] = (r, [c] * ins.width)
        self.defs = [(r, list(v) + [0.0] * (4 - len(v))) for r, v in self.defs]
        self.nconst = reg
        limit = LIMITS[self.profile][1]
        if reg > limit:
            self.error("D9E041", "d3d9emu: the shader needs %d float constant registers; %s has %d"
                       % (reg, self.profile, limit))

    def assign_inputs(self, code):
        self.inputs = {}
        self.dcls = []
        n = 0
        for ins in code:
            if ins.op != "input":
                continue
            name, idx = _split(ins.semantic)
            if self.stage == "ps" and self.major < 3:
                if name == "COLOR":
                    reg = (R.D3DSPR_INPUT, idx)
                else:
                    reg = (R.D3DSPR_TEXTURE, idx)
                self.dcls.append(Instruction(R.D3DSIO_DCL, "dcl", dcl=Dcl(Dst(reg[0], reg[1], 0xF), 0, 0)))
            else:
                reg = (R.D3DSPR_INPUT, n)
                n += 1
                usage = getattr(R, "D3DDECLUSAGE_" + _USAGE.get(name, "TEXCOORD"))
                self.dcls.append(Instruction(R.D3DSIO_DCL, "dcl", dcl=Dcl(Dst(reg[0], reg[1], 0xF), usage, idx)))
            self.inputs[id(ins)] = reg

    def assign_outputs(self, outputs):
        self.out_regs = []
        n = 0
        for sem, opnd in outputs:
            name, idx = _split(sem)
            if self.stage == "vs" and self.major < 3:
                if name == "POSITION":
                    reg = (R.D3DSPR_RASTOUT, R.D3DSRO_POSITION)
                elif name == "FOG":
                    reg = (R.D3DSPR_RASTOUT, R.D3DSRO_FOG)
                elif name == "PSIZE":
                    reg = (R.D3DSPR_RASTOUT, R.D3DSRO_POINT_SIZE)
                elif name == "COLOR":
                    reg = (R.D3DSPR_ATTROUT, idx)
                else:
                    reg = (R.D3DSPR_TEXCRDOUT, idx)
            elif self.stage == "vs":
                reg = (R.D3DSPR_OUTPUT, n)
                n += 1
                usage = getattr(R, "D3DDECLUSAGE_" + _USAGE.get(name, "TEXCOORD"))
                self.dcls.append(Instruction(R.D3DSIO_DCL, "dcl", dcl=Dcl(Dst(reg[0], reg[1], 0xF), usage, idx)))
            else:
                reg = (R.D3DSPR_DEPTHOUT, 0) if name == "DEPTH" else (R.D3DSPR_COLOROUT, idx)
            self.out_regs.append(reg)

    # ---- emission --------------------------------------------------------------------------
    def emit_code(self, code, outputs, kills):
        pos = {id(ins): n for n, ins in enumerate(code)}
        # live ranges: index of the last instruction reading each value
        last = {}
        for n, ins in enumerate(code):
            for a in ins.args:
                last[id(a.ins)] = n
            refs = ins.refs or ()
            if ins.op == "lphi":
                refs = refs[:ins.n_first]
            for r in refs:
                last[id(r.ins)] = n
        end = len(code)
        for _, o in outputs:
            last[id(o.ins)] = end
        for k in kills:
            last[id(k.ins)] = end
        # loops: the back edge writes each carried value at endrep, and everything defined
        # before a loop and read inside it must survive every iteration
        for ins in code:
            if ins.op in ("else_b", "endif_b"):
                # a variable the branch changed and nothing reads afterwards has a dead phi:
                # its branch values were never computed, so the markers must not write it
                ins.phis = [phi for phi in ins.phis if id(phi) in pos]
        stack = []
        for n, ins in enumerate(code):
            if ins.op == "rep_i":
                stack.append(n)
            elif ins.op == "endrep":
                start = stack.pop()
                ins.lphis = [lp for lp in ins.lphis if id(lp) in pos]      # the live carried values
                for lp in ins.lphis:
                    last[id(lp)] = max(last.get(id(lp), 0), n)
                    for r in lp.refs[lp.n_first:]:
                        last[id(r.ins)] = max(last.get(id(r.ins), 0), n)
                for m in range(start + 1, n):
                    inner = code[m]
                    reads = [a.ins for a in inner.args] + [r.ins for r in inner.refs or ()]
                    for x in reads:
                        if pos.get(id(x), end) < start:
                            last[id(x)] = max(last.get(id(x), 0), n)
        # a 'urel' is read where it is used: its index stays live until then
        for ins in reversed(code):
            if ins.op == "urel" and id(ins) in last:
                a = ins.args[0].ins
                last[id(a)] = max(last.get(id(a), 0), last[id(ins)])
        release_at = {}
        for k, n in last.items():
            release_at.setdefault(n, []).append(k)
        self.temp_of = {}
        self.comp_of = {}        # a scalar value packed into one component of its temporary
        self.partial = {}        # temporary -> its free components, while scalars share it
        self.free = []
        self.ntemps = 0
        uses = {}
        for ins in code:
            for a in ins.args:
                uses[id(a.ins)] = uses.get(id(a.ins), 0) + 1
            for r in ins.refs or ():
                uses[id(r.ins)] = uses.get(id(r.ins), 0) + 1
        for _, o in outputs:
            uses[id(o.ins)] = uses.get(id(o.ins), 0) + 1
        for k in kills:
            uses[id(k.ins)] = uses.get(id(k.ins), 0) + 1
        regions = any(ins.op in MARKERS for ins in code)
        self.direct = {}
        self.done_outputs = set()
        if self.stage == "vs" and not regions:
            for n_out, ((sem, o), reg) in enumerate(zip(outputs, self.out_regs)):
                i = o.ins
                if (i.op not in LEAVES and uses.get(id(i)) == 1 and not o.neg
                        and o.swz == tuple(range(i.width)) and id(i) not in self.direct):
                    self.direct[id(i)] = reg
                    self.done_outputs.add(n_out)
        self.member_of = {}
        for ins in code:
            if ins.op != "pack" or regions:
                continue
            for p_, r in enumerate(ins.refs):
                m = r.ins
                if (m.op not in LEAVES + ("pack", "phi", "lphi") and m.width == 1 and r.comp == 0
                        and not r.neg and uses.get(id(m)) == 1 and id(m) not in self.member_of):
                    self.member_of[id(m)] = (ins, p_)
        for n, ins in enumerate(code):
            if ins.op in LEAVES:
                continue
            self.a0_pinned = set()
            if ins.op in MARKERS:
                self.emit_marker(ins)
            elif ins.op == "lphi":
                t = self.alloc()
                self.temp_of[id(ins)] = t
                self.write_refs(t, ins.refs[:ins.n_first])
            elif ins.op == "phi":
                pass             # written at the end of each branch (emit_marker)
            else:
                self.emit_ins(ins)
            # free the temps whose last use was this position
            for k in release_at.get(n, ()):
                if k in self.temp_of:
                    self.release_value(k)
            if id(ins) not in last and ins.op not in MARKERS:
                self.release(ins, n, last, force=True)
        for k in kills:
            src = self.src(k, 4)
            if src.reg_type != R.D3DSPR_TEMP:
                t = self.scratch()
                self.instr("mov", Dst(R.D3DSPR_TEMP, t, 0xF), [src])
                src = Src(R.D3DSPR_TEMP, t)
            self.out.append(Instruction(R.D3DSIO_TEXKILL, "texkill", dst=Dst(src.reg_type, src.index, 0xF)))
            self.slots += 1
        for n_out, ((sem, o), reg) in enumerate(zip(outputs, self.out_regs)):
            if n_out in self.done_outputs:
                continue
            w = len(o.swz)
            mask = (1 << w) - 1
            self.instr("mov", Dst(reg[0], reg[1], mask), [self.src(o, w)], legal_dst=True)

    def emit_marker(self, ins):
        """if b# / else / endif / rep i# / endrep, with the phi and loop-carried writes."""
        op = ins.op
        if op == "if_b":
            self.a0.clear()
            self.flow("IF", "if", Src(R.D3DSPR_CONSTBOOL, self.flow_base[id(ins.param)]))
        elif op == "else_b":
            for phi in ins.phis:
                if id(phi) not in self.temp_of:
                    self.temp_of[id(phi)] = self.alloc()
                self.write_refs(self.temp_of[id(phi)], phi.refs[:phi.n_first])
            self.a0.clear()
            self.flow("ELSE", "else")
        elif op == "endif_b":
            for phi in ins.phis:
                self.write_refs(self.temp_of[id(phi)], phi.refs[phi.n_first:])
            self.a0.clear()
            self.flow("ENDIF", "endif")
        elif op == "rep_i":
            self.a0.clear()
            self.flow("REP", "rep", Src(R.D3DSPR_CONSTINT, self.flow_base[id(ins.param)]))
        elif op == "endrep":
            # the carried values take their end-of-iteration values as a parallel copy: staged
            # through temporaries when one reads another carried value
            carried = {id(lp) for lp in ins.lphis}
            writes = []
            for lp in ins.lphis:
                back = lp.refs[lp.n_first:]
                if all(r.ins is lp and r.comp == k and not r.neg for k, r in enumerate(back)):
                    continue
                writes.append((lp, back))
            hazard = any(r.ins is not lp or r.comp != k or r.neg
                         for lp, back in writes for k, r in enumerate(back) if id(r.ins) in carried)
            if hazard:
                staged = []
                for lp, back in writes:
                    t = self.alloc()
                    self.write_refs(t, back)
                    staged.append((lp, t))
                for lp, t in staged:
                    w = lp.n_first
                    self.instr("mov", Dst(R.D3DSPR_TEMP, self.temp_of[id(lp)], (1 << w) - 1),
                               [Src(R.D3DSPR_TEMP, t)])
                    self.free.append(t)
            else:
                for lp, back in writes:
                    self.write_refs(self.temp_of[id(lp)], back, skip_self=lp)
            self.a0.clear()
            self.flow("ENDREP", "endrep")

    def flow(self, opname, name, src=None):
        self.out.append(Instruction(getattr(R, "D3DSIO_" + opname), name, srcs=(src,) if src is not None else ()))
        self.slots += 1

    def write_refs(self, t, refs, skip_self=None):
        """Component i of temporary t = refs[i], by masked movs grouped by source value."""
        groups = {}
        for i, r in enumerate(refs):
            if skip_self is not None and r.ins is skip_self and r.comp == i and not r.neg:
                continue
            groups.setdefault((id(r.ins), r.neg), (r, []))[1].append((i, r.comp))
        for (_, neg), (r, items) in groups.items():
            mask = 0
            sw = [0, 0, 0, 0]
            for i, c in items:
                mask |= 1 << i
                sw[i] = c
            src = self.src(Opnd(r.ins, [0], neg), 1)
            src = dataclasses.replace(src, swizzle=self._swz_for(r.ins, sw, mask))
            self.instr("mov", Dst(R.D3DSPR_TEMP, t, mask), [src])

    def release(self, ins, n, last, force=False):
        if id(ins) in self.temp_of and (force or last.get(id(ins)) == n):
            self.release_value(id(ins))

    def release_value(self, k):
        """Free the temporary of value k (its component, for a packed scalar)."""
        t = self.temp_of.pop(k)
        c = self.comp_of.pop(k, None)
        if c is None:
            self.free.append(t)
            return
        comps = self.partial[t]
        comps.add(c)
        if len(comps) == 4:
            del self.partial[t]
            self.free.append(t)

    def alloc_scalar(self):
        """A (temporary, component) for a scalar value: a free component of a temporary other
        scalars use, else component x of a new one (fxc packs scalars the same way; a whole
        register each runs vs_2_0's 12 out on programs with many live scalars)."""
        for t in sorted(self.partial):
            comps = self.partial[t]
            if comps:
                c = min(comps)
                comps.remove(c)
                return t, c
        t = self.alloc()
        self.partial[t] = {1, 2, 3}
        return t, 0

    def alloc(self):
        if self.free:
            self.free.sort()
            return self.free.pop(0)
        t = self.ntemps
        self.ntemps += 1
        return t

    def scratch(self):
        """A temporary for one instruction's legalisation; freed once it is emitted."""
        t = self.alloc()
        self._scratch.append(t)
        return t


    def error(self, code, msg):
        self.diags.error(self.loc, code, msg)
        raise CodegenError()

    def src(self, opnd, width):
        """A Src for an operand read into `width` destination components (no legalisation)."""
        ins = opnd.ins
        comps = list(opnd.swz)
        if ins.op == "const":
            reg, slot = self.const_loc[id(ins)]
            comps = [slot[c] for c in comps]
            rt, idx = R.D3DSPR_CONST, reg
        elif ins.op == "uniform":
            rt, idx = R.D3DSPR_CONST, self.uniform_base[id(ins.param)] + ins.offset
        elif ins.op == "urel":
            return self.rel_src(opnd, width)
        elif ins.op == "input":
            rt, idx = self.inputs[id(ins)]
        else:
            rt, idx = R.D3DSPR_TEMP, self.temp_of[id(ins)]
            c = self.comp_of.get(id(ins))
            if c is not None:
                comps = [c] * len(comps)
        if len(comps) == 1:
            sw = (comps[0],) * 4
        else:
            sw = tuple(comps[:width]) + (comps[min(width, len(comps)) - 1],) * (4 - min(width, len(comps)))
        return Src(rt, idx, sw, R.D3DSPSM_NEG if opnd.neg else R.D3DSPSM_NONE)

    def _swizzle(self, comps, width):
        if len(comps) == 1:
            return (comps[0],) * 4
        return tuple(comps[:width]) + (comps[min(width, len(comps)) - 1],) * (4 - min(width, len(comps)))

    def rel_src(self, opnd, width):
        """c[a0.k + n] for a 'urel' operand, loading its index into a0 first when needed."""
        ins = opnd.ins
        reg = self.uniform_base[id(ins.param)] + ins.offset
        sw = self._swizzle(list(opnd.swz), width)
        mod = R.D3DSPSM_NEG if opnd.neg else R.D3DSPSM_NONE
        k = self.load_a0(ins.args[0])
        src = Src(R.D3DSPR_CONST, reg, sw, mod, RelAddr(R.D3DSPR_ADDR, 0, (k,) * 4))
        if self.major < 2:
            # vs_1_1: one address component, so the value is copied out at once
            t = self.scratch()
            self.raw("mov", Dst(R.D3DSPR_TEMP, t, 0xF), [Src(R.D3DSPR_CONST, reg, IDENTITY_SWIZZLE, 0, src.rel)])
            return Src(R.D3DSPR_TEMP, t, sw, mod)
        return src

    def load_a0(self, index_opnd):
        """The a0 component holding the index operand's value (emitting mova when it does not)."""
        key = index_opnd.key()
        for n, (k, comp) in enumerate(self.a0):
            if k == key:
                self.a0.append(self.a0.pop(n))
                self.a0_pinned.add(comp)
                return comp
        slots = 1 if self.major < 2 else 4
        used = {c for _, c in self.a0}
        free = [c for c in range(slots) if c not in used]
        if free:
            comp = free[0]
        else:
            victim = next(n for n, (_, c) in enumerate(self.a0) if c not in self.a0_pinned)
            comp = self.a0.pop(victim)[1]
        src = self.src(index_opnd, 1)
        if self.major < 2:
            self.raw("mov", Dst(R.D3DSPR_ADDR, 0, 1 << comp), [src])
        else:
            self.raw("mova", Dst(R.D3DSPR_ADDR, 0, 1 << comp), [Src(src.reg_type, src.index, (src.swizzle[0],) * 4,
                                                                  src.modifier, src.rel)])
        self.a0.append((key, comp))
        self.a0_pinned.add(comp)
        return comp

    def instr(self, op, dst, srcs, sat=False, legal_dst=False):
        """Emit one instruction, first moving sources that break a read-port or swizzle rule."""
        srcs = list(srcs)
        scalar = op in ("rcp", "rsq", "exp", "log", "pow")
        width = len(dst.components)
        # read ports: one distinct register per type among c#, v#, t#
        for rtype in (R.D3DSPR_CONST, R.D3DSPR_INPUT, R.D3DSPR_TEXTURE):
            regs = []
            for s in srcs:
                if s.reg_type == rtype and (s.index, s.rel) not in regs:
                    regs.append((s.index, s.rel))
            for extra in regs[1:]:
                t = self.scratch()
                self.raw("mov", Dst(R.D3DSPR_TEMP, t, 0xF), [Src(rtype, extra[0], IDENTITY_SWIZZLE, 0, extra[1])])
                srcs = [Src(R.D3DSPR_TEMP, t, s.swizzle, s.modifier)
                        if (s.reg_type, s.index, s.rel) == (rtype,) + extra else s for s in srcs]
        if self.stage == "ps" and self.major == 2 and self.minor == 0:
            # the components each source is read in: dp3/dp4 read xyz/xyzw whatever the mask
            read = {"dp3": 0x7, "dp4": 0xF}.get(op, dst.write_mask)
            srcs = [self.ps20_swizzle(s, read) for s in srcs]
        if scalar:
            srcs = [dataclasses.replace(s, swizzle=(s.swizzle[0],) * 4) for s in srcs]
        self.raw(op, Dst(dst.reg_type, dst.index, dst.write_mask, saturate=sat), srcs)
        self.free.extend(self._scratch)
        self._scratch = []

    def ps20_swizzle(self, s, read):
        """A source swizzle ps_2_0 accepts (a replicate or one of PS20_SWIZZLES) agreeing with
        s on the components `read` (a mask), else the components gathered into a temporary."""
        need = {i: s.swizzle[i] for i in range(4) if read >> i & 1}
        if len(set(need.values())) == 1:
            v = next(iter(need.values()))
            return Src(s.reg_type, s.index, (v,) * 4, s.modifier)
        for cand in PS20_SWIZZLES:
            if all(cand[i] == c for i, c in need.items()):
                return Src(s.reg_type, s.index, cand, s.modifier)
        # gather the needed components in place with replicate movs
        t = self.scratch()
        for i, c in need.items():
            self.raw("mov", Dst(R.D3DSPR_TEMP, t, 1 << i), [Src(s.reg_type, s.index, (c,) * 4)])
        return Src(R.D3DSPR_TEMP, t, (0, 1, 2, 3), s.modifier)

    def raw(self, op, dst, srcs):
        opc = getattr(R, "D3DSIO_" + _OPC[op])
        self.out.append(Instruction(opc, op if op != "sat" else "mov", dst=dst, srcs=tuple(srcs)))
        self.slots += _SLOTS.get(op, 1)

    def emit_ins(self, ins):
        if ins.op == "pack":
            if id(ins) in self.direct:
                rt, t = self.direct[id(ins)]
            else:
                if id(ins) not in self.temp_of:
                    self.temp_of[id(ins)] = self.alloc()
                rt, t = R.D3DSPR_TEMP, self.temp_of[id(ins)]
            groups = {}
            for i, r in enumerate(ins.refs):
                if self.member_of.get(id(r.ins), (None,))[0] is ins:
                    continue
                key = (id(r.ins), r.neg)
                groups.setdefault(key, (r, []))[1].append((i, r.comp))
            for (_, neg), (r, items) in groups.items():
                mask = 0
                sw = [0, 0, 0, 0]
                for i, c in items:
                    mask |= 1 << i
                    sw[i] = c
                src = self.src(Opnd(r.ins, [0, 1, 2, 3][:1], neg), 1)
                src = dataclasses.replace(src, swizzle=self._swz_for(r.ins, sw, mask))
                self.instr("mov", Dst(rt, t, mask), [src])
            return
        w = ins.width
        srcs = [self.src(a, len(a.swz) if ins.op in ("dp3", "dp4") else w) for a in ins.args]
        dst = self.dst_for(ins)
        if ins.op == "sat":
            self.instr("mov", dst, srcs, sat=True)
        else:
            self.instr(ins.op, dst, srcs)

    def dst_for(self, ins):
        """Where an instruction writes: an output register (vs results used only there), a
        component of the pack that is its only reader, or a new temporary."""
        w = ins.width
        if id(ins) in self.direct:
            rt, idx = self.direct[id(ins)]
            return Dst(rt, idx, (1 << w) - 1)
        if id(ins) in self.member_of:
            pack, pos = self.member_of[id(ins)]
            if id(pack) in self.direct:
                rt, idx = self.direct[id(pack)]
            else:
                if id(pack) not in self.temp_of:
                    self.temp_of[id(pack)] = self.alloc()
                rt, idx = R.D3DSPR_TEMP, self.temp_of[id(pack)]
            return Dst(rt, idx, 1 << pos)
        if w == 1 and self.major >= 2:
            t, c = self.alloc_scalar()
            self.temp_of[id(ins)] = t
            self.comp_of[id(ins)] = c
            return Dst(R.D3DSPR_TEMP, t, 1 << c)
        t = self.alloc()
        self.temp_of[id(ins)] = t
        return Dst(R.D3DSPR_TEMP, t, (1 << w) - 1)

    def _swz_for(self, ins, sw, mask):
        if ins.op == "const":
            reg, slot = self.const_loc[id(ins)]
            sw = [slot[c] if mask >> i & 1 else 0 for i, c in enumerate(sw)]
        elif id(ins) in self.comp_of:
            sw = [self.comp_of[id(ins)]] * 4
        last = max(i for i in range(4) if mask >> i & 1)
        first = min(i for i in range(4) if mask >> i & 1)
        return tuple(sw[i] if mask >> i & 1 else sw[first if i < first else last] for i in range(4))

    # ---- program ---------------------------------------------------------------------------
    def program(self):
        temps, _, slots = LIMITS[self.profile]
        if self.ntemps > temps:
            self.error("D9E040", "d3d9emu: the shader needs %d temporary registers; %s has %d"
                       % (self.ntemps, self.profile, temps))
        if self.slots > slots:
            if self.stage == "ps" and self.major == 2:
                self.error("X5608", "Compiled shader code uses too many arithmetic instruction slots "
                           "(%d). Max. allowed by the target (%s) is %d." % (self.slots, self.profile, slots))
            self.error("X5609", "Compiled shader code uses too many instruction slots (%d). Max. allowed "
                       "by the target (%s) is %d." % (self.slots, self.profile, slots))
        defs = [Instruction(R.D3DSIO_DEF, "def", dst=Dst(R.D3DSPR_CONST, reg, 0xF), values=tuple(vals))
                for reg, vals in self.defs]
        return self.dcls, defs, self.out


def _ref(opnd):
    from .ir import Ref
    return Ref(opnd.ins, opnd.swz[0], opnd.neg)


def build_program(version, dcls, defs, code, ctab_bytes):
    ins = tuple(dcls) + tuple(defs) + tuple(code)
    comments = (Comment(ctab_bytes, 0),) if ctab_bytes else ()
    return Program(version, ins, comments)


def tokens_of(program):
    return encode(program)
