"""Typed AST -> IR for one entry point: calls inlined, loops unrolled, branches flattened.

The lowering runs the function symbolically. A variable's value is a list of scalar `Ref`s
(numeric; matrices row by row), a dict (struct) or a list (array). `if` on a value known only
at run time evaluates both branches and merges the variables they change with selects;
`return`/`break`/`continue` under such a condition set flags that guard the code after them.
Loops must have a trip count known at compile time (SM2 has no dynamic loops) and are unrolled.
"""
import math

from . import ast as A
from . import types as T
from . import flow
from .diag import Loc
from .ir import Builder, FoldError, Ins, Ref

MAX_UNROLL = 1024


class LowerError(Exception):
    """An error already reported to the diagnostics; stop lowering this entry."""


class Struct(dict):
    pass


class Env:
    """Variables by declaration (id of the VarDecl/Param) -> value; flags '$done' etc."""

    def __init__(self, vars=None):
        self.vars = dict(vars or {})

    def copy(self):
        return Env({k: _copy(v) for k, v in self.vars.items()})


def _copy(v):
    if isinstance(v, Struct):
        return Struct({k: _copy(x) for k, x in v.items()})
    if isinstance(v, list) and v and not isinstance(v[0], Ref):
        return [_copy(x) for x in v]
    return list(v) if isinstance(v, list) else v


class Lowerer:
    def __init__(self, module, func, profile, diags, optimize=True, compile_args=(), row_major=False):
        from .sema import PROFILES
        self.module = module
        self.func = func
        self.profile = profile
        self.stage, self.major, self.minor = PROFILES[profile]
        self.ps = self.stage == "ps"
        self.b = Builder(optimize)
        self.diags = diags
        self.compile_args = list(compile_args)
        self.row_major_default = row_major
        self.env = Env()
        self.statics_done = False
        self.call_depth = 0
        self.used_params = {}
        self.outputs = []          # [(semantic, refs, loc)]
        self.kill = []
        self.path = []             # run-time conditions of the branches being lowered
        # static flow control (if b#, rep i#): vs_2_0 and later, ps_2_x, ps_3_0
        self.static_flow = (self.stage == "vs" and self.major >= 2) or \
            (self.stage == "ps" and (self.major, self.minor) >= (2, 1))
        self.flow_params = {}      # id(symbol) -> symbol of the uniforms in b#/i# registers
        self.flow_kind = {}        # id(symbol) -> "bool" | "int" (used in this entry point)

    # ---- errors ----------------------------------------------------------------------------
    def fail(self, loc, code, msg):
        self.diags.error(loc, code, msg)
        raise LowerError()

    # ---- entry -----------------------------------------------------------------------------
    def run(self):
        f = self.func
        if self.static_flow:
            self.flow_params = flow.classify(f)
        try:
            self.init_statics()
            args = []
            bound = list(self.compile_args)
            for i, p in enumerate(f.params):
                t = p.resolved_type
                if "uniform" in p.qualifiers:
                    if bound:
                        e = bound.pop(0)
                        args.append(self.coerce(self.expr(e), e.type, t, e.loc))
                    else:
                        args.append(self.uniform_value(_ParamSym(p), t, 0))
                elif "out" in p.qualifiers:
                    args.append(self.zero(t))
                else:
                    args.append(self.input_value(t, p.semantic, p))
            ret, outs = self.inline(f, args, f.name_loc)
            for i, p in enumerate(f.params):
                if "out" in p.qualifiers or "inout" in p.qualifiers:
                    self.collect_outputs(p.resolved_type, outs[i], p.semantic)
            if not isinstance(f.resolved_type, T.Void):
                self.collect_outputs(f.resolved_type, ret, f.semantic)
        except FoldError as e:
            self.diags.error(f.name_loc, "X3005" if False else "D9E020",
                             "d3d9emu: a constant expression gives an infinity or NaN in '%s', which "
                             "%s does not allow" % (e.op, self.profile))
            raise LowerError()
        return self.outputs

    def init_statics(self):
        for sym in self.module.statics:
            d = sym.decl
            if d.init is not None and not isinstance(d.init, A.SamplerState):
                self.env.vars[id(d)] = self.initial(d.init, sym.type)
            else:
                self.env.vars[id(d)] = self.zero(sym.type)

    def input_value(self, t, sem, where):
        if isinstance(t, T.Struct):
            v = Struct()
            for fname, ft, fsem in t.fields:
                v[fname] = self.input_value(ft, fsem or sem, where)
            return v
        if not isinstance(t, T.Numeric):
            self.fail(where.loc, "X4502", "semantic '%s' needs a numeric type" % sem)
        refs = self.b.leaf("input", 4, semantic=sem.upper())
        n = t.components()
        if n > 4:
            self.fail(where.loc, "D9E021", "d3d9emu: a %s shader input wider than float4 is not supported" % self.stage)
        if t.base in ("int", "uint"):
            # integer inputs arrive as integer-valued floats (UBYTE4, SHORTn, D3DCOLOR streams);
            # fxc reads them as they are, without a conversion
            return refs[:n]
        return self.convert_base(refs[:n], "float", t.base)

    def collect_outputs(self, t, v, sem):
        if isinstance(t, T.Struct):
            for fname, ft, fsem in t.fields:
                self.collect_outputs(ft, v[fname], fsem or sem)
            return
        self.outputs.append((sem.upper(), list(v), None))

    # ---- values ----------------------------------------------------------------------------
    def zero(self, t):
        if isinstance(t, T.Numeric):
            return self.b.const([0.0] * t.components())
        if isinstance(t, T.Struct):
            return Struct({n: self.zero(ft) for n, ft, _ in t.fields})
        if isinstance(t, T.Array):
            return [self.zero(t.elem) for _ in range(t.n)]
        return None

    def broadcast(self, refs, t):
        if isinstance(t, T.Numeric):
            return self.convert_base(refs * t.components(), "float", t.base) if len(refs) == 1 else refs
        if isinstance(t, T.Struct):
            return Struct({n: self.broadcast(refs, ft) for n, ft, _ in t.fields})
        if isinstance(t, T.Array):
            return [self.broadcast(refs, t.elem) for _ in range(t.n)]
        return None

    def initial(self, init, t):
        if isinstance(init, A.InitList):
            flat = []
            for it in _leaves(init):
                v = self.expr(it)
                flat.extend(self.flatten(v, it.type))
            return self.unflatten(flat, t)
        v = self.expr(init)
        return self.coerce(v, init.type, t, init.loc)

    def flatten(self, v, t):
        if isinstance(t, T.Numeric):
            return list(v)
        if isinstance(t, T.Struct):
            out = []
            for n, ft, _ in t.fields:
                out.extend(self.flatten(v[n], ft))
            return out
        if isinstance(t, T.Array):
            out = []
            for x in v:
                out.extend(self.flatten(x, t.elem))
            return out
        return []

    def unflatten(self, flat, t):
        flat = list(flat)

        def take(tt):
            if isinstance(tt, T.Numeric):
                n = tt.components()
                part, flat[:n] = flat[:n], []
                if len(part) < n:
                    part += self.b.const([0.0] * (n - len(part)))
                return part
            if isinstance(tt, T.Struct):
                return Struct({n: take(ft) for n, ft, _ in tt.fields})
            if isinstance(tt, T.Array):
                return [take(tt.elem) for _ in range(tt.n)]
            return None
        return take(t)

    def uniform_value(self, sym, t, offset, rel=None):
        """Refs of a uniform (or part of one) starting at register `offset` of parameter sym;
        `rel` (one ref) adds a run-time register index (relative addressing)."""
        self.used_params[id(sym)] = sym

        def regs_at(off):
            if rel is None:
                return self.b.leaf("uniform", 4, param=sym, offset=off)
            return self.b.rel_leaf(sym, off, rel)
        if isinstance(t, T.Numeric):
            if t.kind == "matrix":
                row_major = t.row_major if t.row_major is not None else self.row_major_default
                refs = []
                for i in range(t.rows):
                    for j in range(t.cols):
                        if row_major:
                            refs.append(regs_at(offset + i)[j])
                        else:
                            refs.append(regs_at(offset + j)[i])
                return refs
            return regs_at(offset)[:t.components()]
        if isinstance(t, T.Struct):
            v = Struct()
            off = offset
            for n, ft, _ in t.fields:
                v[n] = self.uniform_value(sym, ft, off, rel)
                off += register_count(ft, self.row_major_default)
            return v
        if isinstance(t, T.Array):
            size = register_count(t.elem, self.row_major_default)
            return [self.uniform_value(sym, t.elem, offset + i * size, rel) for i in range(t.n)]
        return ("object", sym)

    def uniform_path(self, e):
        """(parameter symbol, register offset) when e names a part of a uniform parameter with
        compile-time indices (gArr, gS.m, gArr[2].m), else None."""
        if isinstance(e, A.Ident):
            sym = e.symbol
            if sym is None or sym.kind != "global" or not sym.uniform or id(sym.decl) in self.env.vars:
                return None
            return sym, 0
        if isinstance(e, A.Member) and isinstance(e.obj.type, T.Struct):
            base = self.uniform_path(e.obj)
            if base is None:
                return None
            off = base[1]
            for n, ft, _ in e.obj.type.fields:
                if n == e.name:
                    return base[0], off
                off += register_count(ft, self.row_major_default)
            return None
        if isinstance(e, A.Index) and isinstance(e.obj.type, T.Array):
            base = self.uniform_path(e.obj)
            if base is None:
                return None
            c = self.expr(e.index)[0].const()
            if c is None:
                return None
            return base[0], base[1] + int(c) * register_count(e.obj.type.elem, self.row_major_default)
        return None

    # ---- conversions -----------------------------------------------------------------------
    def convert_base(self, refs, src, dst):
        if src == dst or dst in ("float", "half", "double") and src in ("float", "half", "double", "int", "uint", "bool"):
            return refs
        if dst == "bool":
            return self.ne(refs, self.b.const([0.0]))
        if dst in ("int", "uint") and src in ("float", "half", "double"):
            return self.trunc(refs)
        return refs

    def coerce(self, v, src, dst, loc=None):
        if isinstance(dst, T.Numeric) and isinstance(src, T.Numeric):
            refs = list(v)
            if len(refs) == 1 and dst.components() > 1:
                refs = refs * dst.components()
            elif src.kind == "matrix" and dst.kind == "matrix":
                refs = [refs[i * src.cols + j] for i in range(dst.rows) for j in range(dst.cols)]
            else:
                refs = refs[:dst.components()]
            return self.convert_base(refs, src.base, dst.base)
        if isinstance(dst, T.Struct) and isinstance(src, T.Numeric):
            if src.components() == 1:
                return self.broadcast(list(v), dst)
            return self.unflatten(list(v), dst)
        if isinstance(dst, T.Numeric) and isinstance(src, T.Struct):
            return self.flatten(v, src)[:dst.components()]
        if isinstance(dst, T.Array) and isinstance(src, T.Numeric):
            return self.broadcast(list(v), dst)
        return v

    # ---- comparisons and selects (0/1 values) ----------------------------------------------
    def sub(self, a, b):
        return self.b.op("add", a, [r.negate() for r in b])

    def lt(self, a, b):
        if self.ps:
            return self.b.op("cmp", self.sub(a, b), self.b.const([0.0]), self.b.const([1.0]))
        return self.b.op("slt", a, b)

    def ge(self, a, b):
        if self.ps:
            return self.b.op("cmp", self.sub(a, b), self.b.const([1.0]), self.b.const([0.0]))
        return self.b.op("sge", a, b)

    def eq(self, a, b):
        if self.ps:
            d = self.abs(self.sub(a, b))
            return self.b.op("cmp", [r.negate() for r in d], self.b.const([1.0]), self.b.const([0.0]))
        return self.b.op("mul", self.b.op("sge", a, b), self.b.op("sge", b, a))

    def ne(self, a, b):
        return self.not_(self.eq(a, b))

    def not_(self, a):
        return self.b.op("add", self.b.const([1.0]), [r.negate() for r in a])

    def select(self, c, a, b):
        """c ? a : b with c 0/1 (component-wise or one component)."""
        n = max(len(a), len(b), len(c))
        a = a * n if len(a) == 1 else a
        b = b * n if len(b) == 1 else b
        c = c * n if len(c) == 1 else c
        if all(x.key() == y.key() for x, y in zip(a, b)):
            return list(a)
        cv = [r.const() for r in c]
        if all(v is not None for v in cv):
            return [x if v != 0.0 else y for v, x, y in zip(cv, a, b)]
        if self.ps:
            return self.b.op("cmp", [r.negate() for r in c], b, a)
        # exact in D3D9 arithmetic: a*1 + b*0 = a and a*0 + b*1 = b (legacy 0 * x = 0)
        t = self.b.op("mul", a, c)
        return self.b.op("mad", b, self.not_(c), t)

    def abs(self, x):
        if self.stage == "vs" and self.major < 2:
            return self.b.op("max", x, [r.negate() for r in x])
        return self.b.op("abs", x)

    def floor(self, x):
        return self.sub(x, self.b.op("frc", x))

    def trunc(self, x):
        fl = self.floor(x)
        ce = [r.negate() for r in self.floor([r.negate() for r in x])]
        return self.select(self.lt(x, self.b.const([0.0])), ce, fl)

    def saturate(self, x):
        if self.ps or self.major >= 3:
            return self.b.op("sat", x)
        return self.b.op("min", self.b.op("max", x, self.b.const([0.0])), self.b.const([1.0]))

    def dot(self, a, b):
        n = min(len(a), len(b))
        a, b = a[:n], b[:n]
        if n == 1:
            return self.b.op("mul", a, b)
        if n == 2:
            return self.b.op("mad", [a[0]], [b[0]], self.b.op("mul", [a[1]], [b[1]]))
        return self.b.op("dp3" if n == 3 else "dp4", a, b)

    def sqrt(self, x):
        return self.b.op("rcp", self.b.op("rsq", x))

    def pow(self, x, y):
        if self.stage == "vs" and self.major < 2:
            return self.b.op("exp", self.b.op("mul", y, self.b.op("log", x)))
        return self.b.op("pow", x, y)

    def rcp(self, x):
        return self.b.op("rcp", x)

    # ---- statements ------------------------------------------------------------------------
    def inline(self, f, args, loc):
        """Run function f with argument values; returns (return value, final param values)."""
        if f.body is None:
            self.fail(loc, "X3501", "'%s': function has no body" % f.name)
        self.call_depth += 1
        if self.call_depth > 64:
            self.fail(loc, "X3500", "'%s': recursive functions not allowed" % f.name)
        saved = self.env.vars.get("$done"), self.env.vars.get("$ret"), self.env.vars.get("$brk"), \
            self.env.vars.get("$cont")
        for p, a in zip(f.params, args):
            self.env.vars[id(p)] = a
        rt = f.resolved_type
        self.env.vars["$ret"] = None if isinstance(rt, T.Void) else self.zero(rt)
        self.env.vars["$done"] = None
        self.env.vars["$brk"] = None
        self.env.vars["$cont"] = None
        self.stmts(f.body.stmts)
        ret = self.env.vars["$ret"]
        outs = [self.env.vars[id(p)] for p in f.params]
        (self.env.vars["$done"], self.env.vars["$ret"], self.env.vars["$brk"],
         self.env.vars["$cont"]) = saved
        self.call_depth -= 1
        return ret, outs

    def guard(self):
        """The combined 'stopped' flag of the code that follows: None (running), True (stopped),
        or refs to a 0/1 value."""
        flags = [self.env.vars.get(k) for k in ("$done", "$brk", "$cont")]
        g = None
        for f in flags:
            if f is None:
                continue
            if f is True:
                return True
            g = f if g is None else self.b.op("max", g, f)
        return g

    def stmts(self, stmts):
        for i, s in enumerate(stmts):
            g = self.guard()
            if g is True:
                return
            if g is not None:
                # the rest runs only where nothing stopped: if (!stopped) { rest }, and inside
                # that branch nothing has stopped
                def rest_fn(rest=stmts[i:]):
                    for k in ("$done", "$brk", "$cont"):
                        if isinstance(self.env.vars.get(k), list):
                            self.env.vars[k] = None
                    self.stmts(rest)
                self.conditional(self.not_(g), rest_fn, None)
                return
            self.stmt(s)

    def conditional(self, c, then_fn, else_fn):
        """Run both branches under a run-time 0/1 condition and merge what they change."""
        cv = c[0].const() if len(c) == 1 else None
        if cv is not None:
            if cv != 0.0:
                then_fn()
            elif else_fn:
                else_fn()
            return
        base = self.env
        t_env = base.copy()
        self.env = t_env
        self.path.append(c)
        then_fn()
        self.path.pop()
        e_env = base.copy()
        if else_fn:
            self.env = e_env
            self.path.append(self.not_(c))
            else_fn()
            self.path.pop()
        self.env = base
        keys = set(t_env.vars) | set(e_env.vars)
        for k in keys:
            if k not in base.vars and not str(k).startswith("$"):
                continue         # a local of a branch
            tv, ev = t_env.vars.get(k), e_env.vars.get(k)
            base.vars[k] = self.merge(c, tv, ev)

    def merge(self, c, tv, ev):
        if tv is ev:
            return tv
        if tv is True or ev is True or tv is None or ev is None:
            # flags: True (stopped) / None (running) / refs
            def as_refs(x):
                if x is True:
                    return self.b.const([1.0])
                if x is None:
                    return self.b.const([0.0])
                return x
            if tv is None and ev is None:
                return None
            if (tv is None or tv is True or isinstance(tv, list)) and \
                    (ev is None or ev is True or isinstance(ev, list)):
                if tv is True and ev is True:
                    return True
                r = self.select(c, as_refs(tv), as_refs(ev))
                cv = [x.const() for x in r]
                if all(v == 1.0 for v in cv):
                    return True
                if all(v == 0.0 for v in cv):
                    return None
                return r
            return tv if ev is None else ev
        if isinstance(tv, Struct):
            return Struct({k: self.merge(c, tv[k], ev[k]) for k in tv})
        if isinstance(tv, list) and tv and not isinstance(tv[0], Ref):
            return [self.merge(c, x, y) for x, y in zip(tv, ev)]
        if isinstance(tv, tuple):
            return tv
        if len(tv) != len(ev):
            return tv
        return self.select(c, tv, ev)

    def stmt(self, s):
        if isinstance(s, A.Block):
            self.stmts(s.stmts)
        elif isinstance(s, A.DeclStmt):
            for d in s.decls:
                t = d.resolved_type
                self.env.vars[id(d)] = self.initial(d.init, t) if d.init is not None else self.zero(t)
        elif isinstance(s, A.ExprStmt):
            self.expr(s.expr)
        elif isinstance(s, A.If) and self.static_if_of(s) is not None:
            sym, neg = self.static_if_of(s)
            self.static_if(sym, s.else_ if neg else s.then, s.then if neg else s.else_)
        elif isinstance(s, A.For) and self.static_rep_of(s) is not None:
            self.static_rep(s, *self.static_rep_of(s))
        elif isinstance(s, A.If):
            c = self.cond_value(s.cond)
            self.conditional(c, lambda: self.stmt(s.then), (lambda: self.stmt(s.else_)) if s.else_ else None)
        elif isinstance(s, A.For):
            if s.init is not None:
                self.stmt(s.init)
            self.loop(s.cond, s.step, s.body, s.loc)
        elif isinstance(s, A.While):
            self.loop(s.cond, None, s.body, s.loc)
        elif isinstance(s, A.DoWhile):
            self.loop(s.cond, None, s.body, s.loc, first=True)
        elif isinstance(s, A.Return):
            if s.value is not None:
                v = self.expr(s.value)
                rt = self.current_return_type(s)
                self.env.vars["$ret"] = self.coerce(v, s.value.type, rt, s.loc)
            self.env.vars["$done"] = True
        elif isinstance(s, A.Break):
            self.env.vars["$brk"] = True
        elif isinstance(s, A.Continue):
            self.env.vars["$cont"] = True
        elif isinstance(s, A.Discard):
            if not self.ps:
                self.fail(s.loc, "X3077", "discard is only valid in pixel shaders")
            kill = self.b.const([-1.0] * 4)
            for c in self.path:          # only where the branches leading here are taken
                kill = self.select(c, kill, self.b.const([0.0]))
            self.kill.append(kill)
            self.env.vars["$done"] = True
        elif isinstance(s, A.Empty):
            pass

    # ---- static flow control ----------------------------------------------------------------
    def static_if_of(self, s):
        if not self.flow_params:
            return None
        hit = flow.if_condition(s.cond)
        if hit is None or id(hit[0]) not in self.flow_params:
            return None
        if any(isinstance(n, A.Discard) for n in A.walk(s)):
            return None         # a discard stays on the flattened path (its kill is selected)
        return hit

    def static_rep_of(self, s):
        if not self.flow_params:
            return None
        hit = flow.counted_loop(s)
        if hit is None or id(hit[1]) not in self.flow_params:
            return None
        return hit

    def static_if(self, sym, then_s, else_s):
        """`if b# ... else ... endif`: both branches lowered as code regions; the variables they
        change meet in 'phi' values (one temporary written at the end of each branch)."""
        b = self.b
        self.used_params[id(sym)] = sym
        self.flow_kind[id(sym)] = "bool"
        b.emit(Ins("if_b", 0, param=sym))
        saved_cse = dict(b.cse)
        base = self.env
        t_env = base.copy()
        self.env = t_env
        if then_s is not None:
            self.stmt(then_s)
        b.cse = dict(saved_cse)
        els = b.emit(Ins("else_b", 0))
        e_env = base.copy()
        self.env = e_env
        if else_s is not None:
            self.stmt(else_s)
        b.cse = dict(saved_cse)
        end = b.emit(Ins("endif_b", 0))
        self.env = base
        phis = []
        for k in set(t_env.vars) | set(e_env.vars):
            if k not in base.vars and not str(k).startswith("$"):
                continue         # a local of a branch
            base.vars[k] = self.phi_merge(t_env.vars.get(k), e_env.vars.get(k), phis)
        els.phis = end.phis = phis

    def phi_merge(self, tv, ev, phis):
        if tv is ev:
            return tv
        if tv is None or tv is True or ev is None or ev is True:       # stop flags
            if (tv is None and ev is None) or (tv is True and ev is True):
                return tv
            def as_refs(x):
                if x is True:
                    return self.b.const([1.0])
                return self.b.const([0.0]) if x is None else x
            return self.phi_merge(as_refs(tv), as_refs(ev), phis)
        if isinstance(tv, Struct):
            return Struct({k: self.phi_merge(tv[k], ev[k], phis) for k in tv})
        if isinstance(tv, tuple):
            return tv
        if isinstance(tv, list) and tv and not isinstance(tv[0], Ref):
            return [self.phi_merge(x, y, phis) for x, y in zip(tv, ev)]
        if len(tv) != len(ev) or all(x.key() == y.key() for x, y in zip(tv, ev)):
            return tv
        ins = self.b.emit(Ins("phi", len(tv), refs=list(tv) + list(ev)))
        ins.n_first = len(tv)
        phis.append(ins)
        return [Ref(ins, i) for i in range(len(tv))]

    def static_rep(self, s, i_decl, n_sym):
        """`for (int i = 0; i < n; ++i)` over a uniform int n: `rep i# ... endrep`, the body
        lowered once; every variable the body assigns is carried by an 'lphi' value (a
        temporary set before the loop and at the end of each iteration)."""
        if flow.has_jumps(s.body):
            self.fail(s.loc, "D9E033", "d3d9emu: break, continue, return and discard are not supported in a "
                      "loop counted by the uniform '%s' (rep i#)" % n_sym.name)
        b = self.b
        self.used_params[id(n_sym)] = n_sym
        self.flow_kind[id(n_sym)] = "int"
        self.stmt(s.init)
        assigned = flow.assigned_decls(s.body)
        assigned[id(i_decl)] = i_decl
        carried = []
        for k, d in assigned.items():
            if k not in self.env.vars:
                continue
            t = d.resolved_type
            flat = self.flatten(self.env.vars[k], t)
            if not flat:
                continue
            ins = b.emit(Ins("lphi", len(flat), refs=list(flat)))
            ins.n_first = len(flat)
            carried.append((k, t, ins))
            self.env.vars[k] = self.unflatten([Ref(ins, j) for j in range(len(flat))], t)
        rep = b.emit(Ins("rep_i", 0, param=n_sym))
        saved_cse = dict(b.cse)
        self.stmt(s.body)
        self.expr(s.step)
        for k, t, ins in carried:
            back = self.flatten(self.env.vars[k], t)
            ins.refs = ins.refs[:ins.n_first] + list(back)
        b.cse = saved_cse
        end = b.emit(Ins("endrep", 0))
        rep.lphis = end.lphis = [ins for _, _, ins in carried]
        for k, t, ins in carried:
            self.env.vars[k] = self.unflatten([Ref(ins, j) for j in range(ins.n_first)], t)

    def current_return_type(self, s):
        return self._ret_types[-1] if getattr(self, "_ret_types", None) else self.func.resolved_type

    def loop(self, cond, step, body, loc, first=False):
        saved_brk, saved_cont = self.env.vars.get("$brk"), self.env.vars.get("$cont")
        self.env.vars["$brk"] = None
        n = 0
        while True:
            if not first:
                if cond is not None:
                    c = self.cond_value(cond)
                    cv = c[0].const()
                    if cv is None:
                        self.fail(cond.loc, "X3511", "unable to unroll loop, loop does not appear to "
                                  "terminate in a timely manner (its condition is not known at compile "
                                  "time; %s has no dynamic loops)" % self.profile)
                    if cv == 0.0:
                        break
            first = False
            n += 1
            if n > MAX_UNROLL:
                self.fail(loc, "X3511", "unable to unroll loop, loop does not appear to terminate in a "
                          "timely manner (%d iterations)" % MAX_UNROLL)
            self.env.vars["$cont"] = None
            self.stmt(body)
            self.env.vars["$cont"] = None
            brk = self.env.vars.get("$brk")
            if brk is True:
                break
            if self.env.vars.get("$done") is True:
                break
            if step is not None:
                if brk is None and self.env.vars.get("$done") is None:
                    self.expr(step)
                else:
                    self.conditional(self.not_(self.guard()), lambda: self.expr(step), None)
            if cond is None and not isinstance(body, A.Block) and brk is None:
                pass
        self.env.vars["$brk"], self.env.vars["$cont"] = saved_brk, saved_cont

    def cond_value(self, e):
        v = self.expr(e)
        t = e.type
        refs = list(v)[:1]
        if isinstance(t, T.Numeric) and t.base == "bool":
            return refs
        return self.ne(refs, self.b.const([0.0]))

    # ---- lvalues ---------------------------------------------------------------------------
    def assign(self, target, value):
        """Store `value` (already of the target's type) into the lvalue expression."""
        if isinstance(target, A.Ident):
            sym = target.symbol
            key = id(sym.decl)
            if sym.kind == "global" and sym.uniform:
                self.used_params[id(sym)] = sym
            self.env.vars[key] = value
            return
        if isinstance(target, A.Member):
            ot = target.obj.type
            cur = self.expr(target.obj)
            if isinstance(ot, T.Struct):
                new = Struct(cur)
                new[target.name] = value
            else:
                new = list(cur)
                if len(new) == 1 and len(target.swizzle) > 1:
                    new = new * 1
                for comp, r in zip(target.swizzle, value):
                    new[comp] = r
            self.assign(target.obj, new)
            return
        if isinstance(target, A.Index):
            ot = target.obj.type
            cur = self.expr(target.obj)
            i = self.try_const_index(target.index, ot)
            if i is None:
                # a store at a run-time index: every element takes the value where the index matches
                idx = self.runtime_index(target.index)
                if isinstance(ot, T.Array):
                    et = ot.elem
                    new = [self.unflatten(self.select(self.eq(idx, self.b.const([float(k)])),
                                                      self.flatten(value, et), self.flatten(c, et)), et)
                           for k, c in enumerate(cur)]
                elif ot.kind == "matrix":
                    new = list(cur)
                    for r in range(ot.rows):
                        row = self.select(self.eq(idx, self.b.const([float(r)])), list(value),
                                          cur[r * ot.cols:(r + 1) * ot.cols])
                        new[r * ot.cols:(r + 1) * ot.cols] = row
                else:
                    new = [self.select(self.eq(idx, self.b.const([float(k)])), [value[0]], [c])[0]
                           for k, c in enumerate(cur)]
                self.assign(target.obj, new)
                return
            if isinstance(ot, T.Array):
                new = list(cur)
                new[i] = value
            elif ot.kind == "matrix":
                new = list(cur)
                new[i * ot.cols:(i + 1) * ot.cols] = value
            else:
                new = list(cur)
                new[i] = value[0]
            self.assign(target.obj, new)
            return
        self.fail(target.loc, "X3025", "l-value specifies const object")

    def const_index(self, e, t):
        i = self.try_const_index(e, t)
        if i is None:
            self.fail(e.loc, "D9E030", "d3d9emu: an index known only at run time cannot be used here (%s)"
                      % self.profile)
        return i

    def try_const_index(self, e, t):
        """The index as an int when known at compile time (checked against the bounds), else None."""
        v = self.expr(e)
        c = v[0].const()
        if c is None:
            return None
        n = t.n if isinstance(t, T.Array) else (t.rows if t.kind == "matrix" else t.cols)
        i = int(c)
        if not 0 <= i < n:
            self.fail(e.loc, "X3504", "array index out of bounds")
        return i

    def runtime_index(self, e):
        """A run-time index as one integer-valued ref (a float index truncates, as HLSL converts
        it to int)."""
        v = self.expr(e)[:1]
        it = e.type
        if isinstance(it, T.Numeric) and it.base in ("float", "half", "double"):
            v = self.trunc(v)
        return v

    def select_element(self, items, idx, elem_t, loc):
        """items[idx] for a run-time idx by a chain of selects (any profile; no address register
        needed). Out-of-range indices give the last element."""
        if len(items) > 256:
            self.fail(loc, "D9E032", "d3d9emu: a run-time index into more than 256 elements is not supported")
        flat = [self.flatten(x, elem_t) if elem_t is not None else list(x) for x in items]
        r = flat[0]
        for i in range(1, len(flat)):
            c = self.ge(idx, self.b.const([float(i)]))
            r = self.select(c, flat[i], r)
        return self.unflatten(r, elem_t) if elem_t is not None else r

    # ---- expressions -----------------------------------------------------------------------
    def expr(self, e):
        m = getattr(self, "x_" + type(e).__name__, None)
        if m is None:
            self.fail(e.loc, "D9E031", "d3d9emu: this expression is not supported by the code generator")
        return m(e)

    def x_Literal(self, e):
        if e.kind == "bool":
            return self.b.const([1.0 if e.value else 0.0])
        if e.kind == "string":
            self.fail(e.loc, "X3020", "strings are not numeric")
        return self.b.const([float(e.value)])

    def x_Ident(self, e):
        sym = e.symbol
        key = id(sym.decl) if not isinstance(sym.decl, _ParamSym) else id(sym.decl.p)
        if key in self.env.vars:
            return self.env.vars[key]
        if sym.kind == "global" and sym.uniform:
            return self.uniform_value(sym, sym.type, 0)
        if sym.kind == "global":
            return self.zero(sym.type)
        self.fail(e.loc, "X4000", "use of potentially uninitialized variable '%s'" % e.name)

    def x_Binary(self, e):
        op = e.op
        rt = e.type
        lt, rtt = e.left.type, e.right.type
        shape = rt
        if op in ("&&", "||"):
            a = self.as_bool(self.expr(e.left), lt, shape)
            b = self.as_bool(self.expr(e.right), rtt, shape)
            return self.b.op("mul" if op == "&&" else "max", a, b)
        opshape = T.Numeric(T.common_base(lt.base, rtt.base), shape.kind, shape.rows, shape.cols)
        a = self.coerce(self.expr(e.left), lt, opshape)
        b = self.coerce(self.expr(e.right), rtt, opshape)
        if op == "+":
            return self.b.op("add", a, b)
        if op == "-":
            return self.sub(a, b)
        if op == "*":
            return self.b.op("mul", a, b)
        if op == "/":
            q = self.b.op("mul", a, self.rcp(b))
            if opshape.base in ("int", "uint"):
                return self.trunc(q)
            return q
        if op == "%":
            q = self.trunc(self.b.op("mul", a, self.rcp(b)))
            return self.b.op("mad", [r.negate() for r in b], q, a)
        if op == "<":
            return self.lt(a, b)
        if op == ">":
            return self.lt(b, a)
        if op == "<=":
            return self.ge(b, a)
        if op == ">=":
            return self.ge(a, b)
        if op == "==":
            return self.eq(a, b)
        if op == "!=":
            return self.ne(a, b)
        self.fail(e.loc, "D9E032", "d3d9emu: the integer operator '%s' needs integer hardware (SM4); "
                  "%s has none" % (op, self.profile))

    def as_bool(self, v, t, shape):
        refs = self.coerce(v, t, T.Numeric(t.base, shape.kind, shape.rows, shape.cols))
        if t.base == "bool":
            return refs
        return self.ne(refs, self.b.const([0.0]))

    def x_Unary(self, e):
        t = e.operand.type
        if e.op in ("++", "--"):
            v = self.expr(e.operand)
            one = self.b.const([1.0 if e.op == "++" else -1.0])
            new = self.b.op("add", v, one)
            self.assign(e.operand, new)
            return new
        v = self.expr(e.operand)
        if e.op == "-":
            return [r.negate() for r in v]
        if e.op == "+":
            return v
        if e.op == "!":
            return self.not_(self.as_bool(v, t, t))
        self.fail(e.loc, "D9E032", "d3d9emu: '~' needs integer hardware (SM4)")

    def x_Postfix(self, e):
        v = self.expr(e.operand)
        one = self.b.const([1.0 if e.op == "++" else -1.0])
        self.assign(e.operand, self.b.op("add", v, one))
        return v

    def x_Assign(self, e):
        tt = e.target.type
        v = self.expr(e.value)
        if e.op != "=":
            cur = self.expr(e.target)
            op = e.op[:-1]
            fake = A.Binary(op, _Pre(cur, tt), _Pre(v, e.value.type), loc=e.loc)
            fake.type = T.Numeric(T.arith_base(T.common_base(tt.base, e.value.type.base)), tt.kind, tt.rows, tt.cols)
            v = self.x_Binary(fake)
            v = self.coerce(v, fake.type, tt)
        else:
            v = self.coerce(v, e.value.type, tt, e.loc)
        self.assign(e.target, v)
        return v

    def x__Pre(self, e):
        return e.value

    def x_Ternary(self, e):
        c = self.expr(e.cond)
        ct = e.cond.type
        a = self.coerce(self.expr(e.a), e.a.type, e.type)
        b = self.coerce(self.expr(e.b), e.b.type, e.type)
        cb = self.as_bool(c, ct, ct)
        return self.select(cb, a, b)

    def x_Comma(self, e):
        self.expr(e.left)
        return self.expr(e.right)

    def x_Constructor(self, e):
        t = e.type
        flat = []
        for a in e.args:
            v = self.expr(a)
            flat.extend(self.convert_base(list(v), a.type.base, t.base))
        if len(flat) == 1:
            flat = flat * t.components()
        return flat

    def x_Cast(self, e):
        v = self.expr(e.operand)
        return self.coerce(v, e.operand.type, e.type, e.loc)

    def x_Member(self, e):
        v = self.expr(e.obj)
        ot = e.obj.type
        if isinstance(ot, T.Struct):
            return v[e.name]
        return [v[i] if len(v) > i else v[0] for i in e.swizzle]

    def x_Index(self, e):
        ot = e.obj.type
        i = self.try_const_index(e.index, ot)
        if i is None:
            return self.dynamic_index(e, ot)
        v = self.expr(e.obj)
        if isinstance(ot, T.Array):
            return v[i]
        if ot.kind == "matrix":
            return v[i * ot.cols:(i + 1) * ot.cols]
        return [v[i]]

    def dynamic_index(self, e, ot):
        """obj[i] with i known only at run time: a uniform array in a vertex shader is read through
        the address register (mova a0.x + c[a0.x + n], as fxc compiles book 2's skinning
        `gFinalXForms[idx]`); anything else is selected by comparisons."""
        idx = self.runtime_index(e.index)
        if isinstance(ot, T.Array) and self.stage == "vs":
            path = self.uniform_path(e.obj)
            if path is not None:
                sym, off = path
                n = register_count(ot.elem, self.row_major_default)
                scaled = idx if n == 1 else self.b.op("mul", idx, self.b.const([float(n)]))
                return self.uniform_value(sym, ot.elem, off, rel=scaled)
        v = self.expr(e.obj)
        if isinstance(ot, T.Array):
            return self.select_element(v, idx, ot.elem, e.loc)
        if ot.kind == "matrix":
            rows = [v[r * ot.cols:(r + 1) * ot.cols] for r in range(ot.rows)]
            return self.select_element(rows, idx, None, e.loc)
        return self.select_element([[x] for x in v], idx, None, e.loc)

    def x_Call(self, e):
        f = e.target
        if isinstance(f, A.FunctionDecl):
            args = []
            for p, a in zip(f.params, e.args):
                if "out" in p.qualifiers:
                    args.append(self.zero(p.resolved_type))
                else:
                    args.append(self.coerce(self.expr(a), a.type, p.resolved_type, a.loc))
            for p in f.params[len(e.args):]:
                args.append(self.coerce(self.expr(p.init), p.init.type, p.resolved_type))
            if not hasattr(self, "_ret_types"):
                self._ret_types = []
            self._ret_types.append(f.resolved_type)
            ret, outs = self.inline(f, args, e.loc)
            self._ret_types.pop()
            for p, a, o in zip(f.params, e.args, outs):
                if "out" in p.qualifiers or "inout" in p.qualifiers:
                    self.assign(a, self.coerce(o, p.resolved_type, a.type))
            return ret
        return self.intrinsic(e)

    # ---- intrinsics ------------------------------------------------------------------------
    def intrinsic(self, e):
        name = e.name
        rt = e.type
        ats = [a.type for a in e.args]
        if name.startswith("tex"):
            self.fail(e.loc, "D9E100", "d3d9emu: texture sampling ('%s') is not supported yet" % name)
        if name in ("ddx", "ddy", "fwidth"):
            self.fail(e.loc, "D9E101", "d3d9emu: '%s' needs ps_2_x gradient instructions, which "
                      "d3d9emu does not generate" % name)
        if name in ("isnan", "isinf", "isfinite", "noise", "clip", "sinh", "cosh", "tanh", "ldexp"):
            self.fail(e.loc, "D9E102", "d3d9emu: the intrinsic '%s' is not supported by the code "
                      "generator yet" % name)
        if name == "mul":
            return self.mul(e)
        if name == "transpose":
            t = ats[0]
            v = self.expr(e.args[0])
            if t.kind != "matrix":
                return v
            return [v[i * t.cols + j] for j in range(t.cols) for i in range(t.rows)]
        if name == "determinant":
            return self.determinant(self.expr(e.args[0]), ats[0])
        if name == "sincos":
            x = self.fl(e.args[0], rt if False else ats[0])
            self.assign(e.args[1], self.coerce(self.b.op("sin", x), ats[0], ats[1]))
            self.assign(e.args[2], self.coerce(self.b.op("cos", x), ats[0], ats[2]))
            return None
        if name == "modf":
            x = self.fl(e.args[0], rt)
            ip = self.trunc(x)
            self.assign(e.args[1], self.coerce(ip, rt, ats[1]))
            return self.sub(x, ip)
        if name in ("dot", "distance", "length", "cross", "normalize", "reflect", "refract",
                    "faceforward", "all", "any", "lit"):
            return self.vector_intrinsic(e, name, ats, rt)
        # component-wise: coerce every argument to the result shape
        shape = rt if isinstance(rt, T.Numeric) else ats[0]
        args = [self.coerce(self.expr(a), at, T.Numeric("float", shape.kind, shape.rows, shape.cols))
                for a, at in zip(e.args, ats)]
        x = args[0]
        b = self.b
        C = b.const
        if name == "abs":
            return self.abs(x)
        if name == "saturate":
            return self.saturate(x)
        if name == "sqrt":
            return self.sqrt(x)
        if name == "rsqrt":
            return b.op("rsq", x)
        if name == "exp2":
            return b.op("exp", x)
        if name == "exp":
            return b.op("exp", b.op("mul", x, C([1.0 / math.log(2.0)])))
        if name == "log2":
            return b.op("log", x)
        if name == "log":
            return b.op("mul", b.op("log", x), C([math.log(2.0)]))
        if name == "log10":
            return b.op("mul", b.op("log", x), C([math.log10(2.0)]))
        if name == "frac":
            return b.op("frc", x)
        if name == "floor":
            return self.floor(x)
        if name == "ceil":
            return [r.negate() for r in self.floor([r.negate() for r in x])]
        if name == "trunc":
            return self.trunc(x)
        if name == "round":
            return self.floor(b.op("add", x, C([0.5])))
        if name == "sign":
            z = C([0.0])
            return self.sub(self.lt(z, x), self.lt(x, z))
        if name == "sin":
            return b.op("sin", x)
        if name == "cos":
            return b.op("cos", x)
        if name == "tan":
            return b.op("mul", b.op("sin", x), self.rcp(b.op("cos", x)))
        if name == "degrees":
            return b.op("mul", x, C([180.0 / math.pi]))
        if name == "radians":
            return b.op("mul", x, C([math.pi / 180.0]))
        if name == "max":
            return b.op("max", x, args[1])
        if name == "min":
            return b.op("min", x, args[1])
        if name == "pow":
            return self.pow(x, args[1])
        if name == "step":
            return self.ge(args[1], x)
        if name == "clamp":
            return b.op("min", b.op("max", x, args[1]), args[2])
        if name == "lerp":
            return b.op("mad", args[2], self.sub(args[1], x), x)
        if name == "smoothstep":
            t = self.saturate(b.op("mul", self.sub(args[2], x), self.rcp(self.sub(args[1], x))))
            return b.op("mul", b.op("mul", t, t), b.op("mad", t, C([-2.0]), C([3.0])))
        if name == "fmod":
            q = self.trunc(b.op("mul", x, self.rcp(args[1])))
            return b.op("mad", [r.negate() for r in args[1]], q, x)
        if name == "atan2":
            return self.atan2(x, args[1])
        if name == "atan":
            return self.atan2(x, C([1.0]))
        if name in ("acos", "asin"):
            return self.acos_asin(x, name)
        self.fail(e.loc, "D9E102", "d3d9emu: the intrinsic '%s' is not supported by the code generator yet" % name)

    def fl(self, a, t):
        v = self.expr(a)
        return self.convert_base(list(v), a.type.base, "float") if isinstance(a.type, T.Numeric) else v

    def vector_intrinsic(self, e, name, ats, rt):
        b = self.b
        vals = [self.fl(a, at) for a, at in zip(e.args, ats)]
        if name == "dot":
            x, y = vals
            n = max(len(x), len(y))
            x = x * n if len(x) == 1 else x
            y = y * n if len(y) == 1 else y
            return self.dot(x, y)
        if name == "length":
            x = vals[0]
            return self.sqrt(self.dot(x, x))
        if name == "distance":
            x, y = vals
            n = min(len(x), len(y)) if len(x) > 1 and len(y) > 1 else max(len(x), len(y))
            x = x * n if len(x) == 1 else x[:n]
            y = y * n if len(y) == 1 else y[:n]
            d = self.sub(x, y)
            return self.sqrt(self.dot(d, d))
        if name == "normalize":
            x = vals[0]
            if len(x) == 1:
                return b.op("mul", x, b.op("rsq", b.op("mul", x, x)))
            return b.op("mul", x, b.op("rsq", self.dot(x, x)))
        if name == "cross":
            x, y = vals
            t = b.op("mul", [x[2], x[0], x[1]], [y[1], y[2], y[0]])
            return b.op("mad", [x[1], x[2], x[0]], [y[2], y[0], y[1]], [r.negate() for r in t])
        if name == "reflect":
            # i - 2 dot(i, n) n as n * (-2 dot(i, n)) + i: the negation is one scalar's, not each
            # component of n's; for i = -v, dot(v, n) (shared with a diffuse term's) doubled.
            # Exact rewrites: negation and doubling are exact, and a dp sums exact negations
            i, n = vals
            k = min(len(i), len(n))
            i, n = i[:k], n[:k]
            if not b.optimize:
                d = self.dot(i, n)
                return b.op("mad", [r.negate() for r in n], b.op("add", d, d), i)
            if all(r.neg for r in i):
                d = self.dot([r.negate() for r in i], n)
                m = b.op("add", d, d)
            else:
                m = b.op("mul", self.dot(i, n), b.const([-2.0]))
            return b.op("mad", n, m, i)
        if name == "refract":
            i, n, eta = vals
            k = min(len(i), len(n))
            i, n = i[:k], n[:k]
            d = self.dot(n, i)
            kk = b.op("mad", b.op("mul", eta, eta), b.op("mad", [r.negate() for r in d], d, b.const([1.0])),
                      b.const([0.0]))
            kk = self.sub(b.const([1.0]), kk)
            s = self.sqrt(kk)
            r = self.sub(b.op("mul", i, eta), b.op("mul", n, b.op("mad", eta, d, s)))
            return self.select(self.lt(kk, b.const([0.0])), b.const([0.0] * k), r)
        if name == "faceforward":
            n, i, ng = vals
            d = self.dot(i, ng)
            return self.select(self.lt(d, b.const([0.0])), n, [r.negate() for r in n])
        if name in ("all", "any"):
            x = vals[0]
            nz = self.ne(x, b.const([0.0]))
            acc = [nz[0]]
            for r in nz[1:]:
                acc = b.op("mul" if name == "all" else "max", acc, [r])
            return acc
        if name == "lit":
            ndl, ndh, m = vals
            z = b.const([0.0])
            spec = self.pow(ndh, m)
            neg = b.op("max", self.lt(ndl, z), self.lt(ndh, z))
            spec = self.select(neg, z, spec)
            one = b.const([1.0])
            return one + b.op("max", ndl, z) + spec + one
        raise AssertionError(name)

    def mul(self, e):
        a, bb = e.args
        at, bt = a.type, bb.type
        x = self.fl(a, at)
        y = self.fl(bb, bt)
        b = self.b
        if at.components() == 1 or bt.components() == 1:
            return b.op("mul", x, y)
        if at.kind == "vector" and bt.kind == "vector":
            n = min(at.cols, bt.cols)
            return self.dot(x[:n], y[:n])
        if at.kind == "vector" and bt.kind == "matrix":
            n = min(at.cols, bt.rows)
            cols = [[y[i * bt.cols + j] for i in range(n)] for j in range(bt.cols)]
            return self.rows_times(x[:n], cols, [[y[i * bt.cols + j] for j in range(bt.cols)] for i in range(n)])
        if at.kind == "matrix" and bt.kind == "vector":
            n = min(at.cols, bt.cols)
            rows = [[x[i * at.cols + j] for j in range(n)] for i in range(at.rows)]
            cols = [[x[i * at.cols + j] for i in range(at.rows)] for j in range(n)]
            return self.rows_times(y[:n], rows, cols)
        # matrix x matrix
        n = min(at.cols, bt.rows)
        out = []
        for i in range(at.rows):
            row = [x[i * at.cols + k] for k in range(n)]
            cols = [[y[k * bt.cols + j] for k in range(n)] for j in range(bt.cols)]
            rows = [[y[k * bt.cols + j] for j in range(bt.cols)] for k in range(n)]
            out.extend(self.rows_times(row, cols, rows))
        return out

    def rows_times(self, v, dots, lines):
        """v . dots[j] for every j: one dot product per output when each dots[j] lies in one
        register (column-major uniforms); else v[0]*lines[0] + v[1]*lines[1] + ... (row-major)."""
        b = self.b
        contiguous = all(len({id(r.ins) for r in d}) == 1 for d in dots)
        lines_contig = all(len({id(r.ins) for r in ln}) == 1 for ln in lines)
        if contiguous or not lines_contig:
            out = []
            for d in dots:
                out.extend(self.dot(v, d))
            return out
        acc = b.op("mul", [v[0]], lines[0])
        for k in range(1, len(v)):
            acc = b.op("mad", [v[k]], lines[k], acc)
        return acc

    def determinant(self, v, t):
        b = self.b
        if t.kind == "scalar":
            return v
        n = t.rows

        def m(i, j):
            return [v[i * n + j]]

        def det(rows, cols):
            if len(rows) == 1:
                return m(rows[0], cols[0])
            acc = None
            for k, c in enumerate(cols):
                sub = det(rows[1:], cols[:k] + cols[k + 1:])
                term = b.op("mul", m(rows[0], c), sub)
                if k % 2:
                    term = [r.negate() for r in term]
                acc = term if acc is None else b.op("add", acc, term)
            return acc
        return det(list(range(n)), list(range(n)))

    def atan2(self, y, x):
        """Abramowitz & Stegun 4.4.49 on min/max of |x|, |y| (error below 1e-5), then the octant."""
        b, C = self.b, self.b.const
        ax, ay = self.abs(x), self.abs(y)
        mx = b.op("max", ax, ay)
        mn = b.op("min", ax, ay)
        t = b.op("mul", mn, self.rcp(mx))
        t2 = b.op("mul", t, t)
        p = C([0.0208351])
        for c in (-0.0851330, 0.1801410, -0.3302995, 0.9998660):
            p = b.op("mad", p, t2, C([c]))
        r = b.op("mul", p, t)
        r = self.select(self.lt(ax, ay), self.sub(C([math.pi / 2]), r), r)
        r = self.select(self.lt(x, C([0.0])), self.sub(C([math.pi]), r), r)
        return self.select(self.lt(y, C([0.0])), [q.negate() for q in r], r)

    def acos_asin(self, x, name):
        """Abramowitz & Stegun 4.4.45 (error below 7e-5)."""
        b, C = self.b, self.b.const
        ax = self.abs(x)
        p = C([-0.0187293])
        for c in (0.0742610, -0.2121144, 1.5707288):
            p = b.op("mad", p, ax, C([c]))
        r = b.op("mul", p, self.sqrt(self.sub(C([1.0]), ax)))
        r = self.select(self.lt(x, C([0.0])), self.sub(C([math.pi]), r), r)
        if name == "asin":
            return self.sub(C([math.pi / 2]), r)
        return r


class _ParamSym:
    """A uniform parameter of the entry function with no compile argument: a constant named
    '$name', as fxc names them."""

    def __init__(self, p):
        self.p = p
        self.name = "$" + p.name
        self.type = p.resolved_type
        self.decl = self
        self.storage = set()
        self.annotations = []
        self.init = None
        self.kind = "global"
        self.uniform = True


class _Pre(A.Expr):
    def __init__(self, value, type):
        super().__init__(loc=None)
        self.value = value
        self.type = type


def _leaves(init):
    for it in init.items:
        if isinstance(it, A.InitList):
            yield from _leaves(it)
        else:
            yield it


def register_count(t, row_major_default=False):
    """float4 registers a uniform of type t takes (the D3DX constant table layout)."""
    if isinstance(t, T.Numeric):
        if t.kind == "matrix":
            rm = t.row_major if t.row_major is not None else row_major_default
            return t.rows if rm else t.cols
        return 1
    if isinstance(t, T.Struct):
        return sum(register_count(ft, row_major_default) for _, ft, _ in t.fields)
    if isinstance(t, T.Array):
        return t.n * register_count(t.elem, row_major_default)
    if isinstance(t, T.Object):
        return 1
    return 0
