"""The shader IR: one straight-line list of vector SSA instructions, close to D3D9 SM2.

`Ins(op, width, args)`: `args` are `Opnd(ins, swz, neg)` reading components `swz` of another
instruction's result (an operand as wide as the instruction, or one component broadcast).
Leaves: 'const' (`values`), 'uniform' (`param`, register offset), 'input' (semantic),
'urel' (`param`, register offset, and one argument: the run-time register index added to it).
'pack' gathers components of several values (`refs`), becoming masked movs.

`Builder` makes instructions with constant folding (the D3D9 rules of `d3d9emu.shader.rules`, through `arith`), exact algebraic
identities (x*1, x+0, x*0 = 0 by the legacy multiply) and hash-consing (CSE); all three are off
with D3DXSHADER_SKIPOPTIMIZATION. `dce` keeps what the outputs need.
"""
from . import arith

# op -> (number of args, component-wise?)
OPS = {
    "mov": 1, "add": 2, "mul": 2, "mad": 3, "dp2": 2, "dp3": 2, "dp4": 2, "rcp": 1, "rsq": 1,
    "exp": 1, "log": 1, "pow": 2, "min": 2, "max": 2, "slt": 2, "sge": 2, "cmp": 3, "frc": 1,
    "abs": 1, "sin": 1, "cos": 1, "lrp": 3, "sat": 1, "tex": 2,
}
SCALAR_OPS = {"rcp", "rsq", "exp", "log", "pow", "sin", "cos"}
DOT_OPS = {"dp2": 2, "dp3": 3, "dp4": 4}


class Ins:
    __slots__ = ("op", "width", "args", "values", "param", "offset", "semantic", "refs", "id", "uses",
                 "loc", "n_first", "phis", "lphis")

    def __init__(self, op, width, args=(), **kw):
        self.op = op
        self.width = width
        self.args = list(args)
        self.values = kw.get("values")
        self.param = kw.get("param")
        self.offset = kw.get("offset", 0)
        self.semantic = kw.get("semantic")
        self.refs = kw.get("refs")
        self.loc = kw.get("loc")
        self.id = -1

    def __repr__(self):
        if self.op == "const":
            return "%%%d = const %s" % (self.id, self.values)
        if self.op == "uniform":
            return "%%%d = uniform %s+%d" % (self.id, self.param.name, self.offset)
        if self.op == "input":
            return "%%%d = input %s" % (self.id, self.semantic)
        if self.op == "pack":
            return "%%%d = pack %s" % (self.id, self.refs)
        return "%%%d = %s.%d %s" % (self.id, self.op, self.width, ", ".join(map(str, self.args)))


class Opnd:
    __slots__ = ("ins", "swz", "neg")

    def __init__(self, ins, swz, neg=False):
        self.ins = ins
        self.swz = tuple(swz)
        self.neg = neg

    def __repr__(self):
        return "%s%%%d.%s" % ("-" if self.neg else "", self.ins.id, "".join("xyzw"[c] for c in self.swz))

    def key(self):
        return (id(self.ins), self.swz, self.neg)


class Ref:
    """One scalar component of a value: (ins, comp, neg)."""
    __slots__ = ("ins", "comp", "neg")

    def __init__(self, ins, comp, neg=False):
        self.ins = ins
        self.comp = comp
        self.neg = neg

    def negate(self):
        return Ref(self.ins, self.comp, not self.neg)

    def const(self):
        """The value when this component is a constant, else None."""
        if self.ins.op == "const":
            v = self.ins.values[self.comp]
            return -v if self.neg else v
        return None

    def key(self):
        return (id(self.ins), self.comp, self.neg)

    def __repr__(self):
        return "%s%%%d.%s" % ("-" if self.neg else "", self.ins.id, "xyzw"[self.comp])


class FoldError(Exception):
    def __init__(self, op):
        self.op = op


class Builder:
    def __init__(self, optimize=True):
        self.code = []
        self.optimize = optimize
        self.cse = {}
        self.consts = {}

    def emit(self, ins):
        ins.id = len(self.code)
        self.code.append(ins)
        return ins

    # ---- leaves ----------------------------------------------------------------------------
    def const(self, values):
        """Refs to constant scalars (one 'const' instruction per distinct scalar value)."""
        out = []
        for v in values:
            v = arith.f32(v)
            if v == 0.0:
                v = 0.0
            key = v
            ins = self.consts.get(key)
            if ins is None:
                ins = self.emit(Ins("const", 1, values=(v,)))
                self.consts[key] = ins
            out.append(Ref(ins, 0))
        return out

    def const_vec(self, values):
        key = ("vec",) + tuple(values)
        ins = self.consts.get(key)
        if ins is None:
            ins = self.emit(Ins("const", len(values), values=tuple(values)))
            self.consts[key] = ins
        return ins

    def rel_leaf(self, param, offset, index_refs):
        """The register `offset + index` of a uniform, the index known only at run time (one
        integer-valued component): 'urel', read through the address register."""
        opnd = self.operand(index_refs)
        key = ("urel", id(param), offset, opnd.key())
        ins = self.cse.get(key)
        if ins is None:
            ins = self.emit(Ins("urel", 4, [opnd], param=param, offset=offset))
            self.cse[key] = ins
        return [Ref(ins, i) for i in range(4)]

    def leaf(self, op, width, **kw):
        key = (op, kw.get("param") and id(kw.get("param")), kw.get("offset"), kw.get("semantic"))
        ins = self.cse.get(key)
        if ins is None:
            ins = self.emit(Ins(op, width, **kw))
            self.cse[key] = ins
        return [Ref(ins, i) for i in range(width)]

    # ---- operands --------------------------------------------------------------------------
    def operand(self, refs):
        """An Opnd reading `refs` (all of one value and one sign), packing when needed."""
        if all(r.ins.op == "const" for r in refs):
            vals = [r.const() for r in refs]
            ins = self.const_vec(vals)
            return Opnd(ins, range(len(vals)))
        first = refs[0]
        if all(r.ins is first.ins and r.neg == first.neg for r in refs):
            return Opnd(first.ins, [r.comp for r in refs], first.neg)
        if all(r.neg for r in refs):
            # -v of a gathered v: the negation is the operand's, the pack is v's (shared with v)
            inner = self.operand([r.negate() for r in refs])
            return Opnd(inner.ins, inner.swz, not inner.neg)
        key = ("pack",) + tuple(r.key() for r in refs)
        if self.optimize and key in self.cse:
            return Opnd(self.cse[key], range(len(refs)))
        ins = self.emit(Ins("pack", len(refs), refs=list(refs)))
        if self.optimize:
            self.cse[key] = ins
        return Opnd(ins, range(len(refs)))

    # ---- arithmetic ------------------------------------------------------------------------
    def op(self, op, *args, width=None):
        """Component-wise op on ref lists (a 1-long list broadcasts); returns refs."""
        n = width or max(len(a) for a in args)
        if op in DOT_OPS:
            n = 1
        args = [a if len(a) == n or op in DOT_OPS else a * n if len(a) == 1 else a[:n] for a in args]
        if self.optimize:
            folded = self.fold(op, args, n)
            if folded is not None:
                return folded
        if op in SCALAR_OPS and n > 1:
            out = []
            for i in range(n):
                out.extend(self.op(op, *[[a[i]] for a in args]))
            return out
        opnds = [self.operand(a) for a in args]
        key = (op,) + tuple(o.key() for o in opnds)
        if self.optimize and op in ("add", "mul", "min", "max") and opnds[1].key() < opnds[0].key() and op in (
                "add", "mul"):
            key = (op, opnds[1].key(), opnds[0].key())
        if self.optimize and key in self.cse:
            ins = self.cse[key]
        else:
            ins = self.emit(Ins(op, n, opnds))
            if self.optimize:
                self.cse[key] = ins
        return [Ref(ins, i) for i in range(n)]

    def fold(self, op, args, n):
        consts = [[r.const() for r in a] for a in args]
        allc = all(v is not None for a in consts for v in a)
        if allc and op not in ("tex",):
            vals = _evaluate(op, consts, n)
            if not all(arith.finite(v) for v in vals):
                raise FoldError(op)
            return self.const(vals)
        # exact identities (component-wise ops only)
        if op == "mul":
            a, b = args
            ca, cb = consts
            if all(v == 0.0 for v in ca) or all(v == 0.0 for v in cb):
                return self.const([0.0] * n)       # legacy multiply: 0 * anything = 0
            if all(v == 1.0 for v in cb):
                return list(a)
            if all(v == 1.0 for v in ca):
                return list(b)
            if all(v == -1.0 for v in cb):
                return [r.negate() for r in a]
            if all(v == -1.0 for v in ca):
                return [r.negate() for r in b]
        if op == "add":
            a, b = args
            if all(v == 0.0 for v in consts[1]):
                return list(a)
            if all(v == 0.0 for v in consts[0]):
                return list(b)
        if op == "mad":
            prod = self.fold("mul", args[:2], n)
            if prod is not None:
                return self.op("add", prod, args[2])
            if all(v == 0.0 for v in consts[2]):
                return self.op("mul", args[0], args[1])
        if op in DOT_OPS:
            a, b = args
            k = DOT_OPS[op]
            live = [i for i in range(k) if not (consts[0][i] == 0.0 or consts[1][i] == 0.0)]
            if not live:
                return self.const([0.0])
            if len(live) < k:
                if len(live) == 1:
                    i = live[0]
                    return self.op("mul", [a[i]], [b[i]])
                if live == list(range(len(live))) and len(live) >= 2:
                    return self.op({2: "dp2", 3: "dp3"}[len(live)], a[:len(live)], b[:len(live)])
        if op == "mov":
            return list(args[0])
        return None


def _evaluate(op, c, n):
    return arith.evaluate(op, c, n)


def live_code(code, roots):
    """The instructions `roots` depend on, in program order (dead code elimination)."""
    need = set()
    stack = list(roots)
    while stack:
        ins = stack.pop()
        if id(ins) in need:
            continue
        need.add(id(ins))
        for a in ins.args:
            stack.append(a.ins)
        if ins.refs:
            for r in ins.refs:
                stack.append(r.ins)
    return [i for i in code if id(i) in need]


def fuse_mad(code, roots):
    """mul + add -> mad where the product has no other reader: the same result, since D3D9's mad
    rounds the product and the sum separately (docs/shader-arithmetic.md R3), in one slot
    fewer. `roots` are the operands read from outside the code (outputs, kills). Rewrites the
    adds in place; the muls become dead."""
    uses = {}
    for ins in code:
        for a in ins.args:
            uses[id(a.ins)] = uses.get(id(a.ins), 0) + 1
        for r in ins.refs or ():
            uses[id(r.ins)] = uses.get(id(r.ins), 0) + 1
    for o in roots:
        uses[id(o.ins)] = uses.get(id(o.ins), 0) + 1
    for ins in code:
        if ins.op != "add":
            continue
        for k in (0, 1):
            m = ins.args[k]
            if m.ins.op != "mul" or uses.get(id(m.ins)) != 1:
                continue
            x, y = m.ins.args

            def through(o):      # the mul's operand as the add reads the product
                swz = [o.swz[c] if len(o.swz) > 1 else o.swz[0] for c in m.swz]
                return Opnd(o.ins, swz, o.neg)
            a, b = through(x), through(y)
            if m.neg:
                a = Opnd(a.ins, a.swz, not a.neg)
            ins.op = "mad"
            ins.args = [a, b, ins.args[1 - k]]
            uses[id(m.ins)] = 0
            break
