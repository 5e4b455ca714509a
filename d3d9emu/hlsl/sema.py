"""Semantic analysis: names, types, implicit conversions, overloads, constant evaluation, and
the profile checks of an entry point, reported the way fxc reports them.

`analyze(program, diags)` types the whole tree in place (every expression's `.type`, every
name's `.symbol`, every call's `.target`) and returns a `Module`. `check_entry(module, name,
profile, diags)` checks one entry point for a profile (semantics, POSITION, recursion).
"""
import math

from . import ast as A
from . import types as T
from .._ffi import lib
from .parser import BUILTIN_TYPES

PROFILES = {"vs_1_1": ("vs", 1, 1), "vs_2_0": ("vs", 2, 0), "vs_2_a": ("vs", 2, 1), "vs_2_x": ("vs", 2, 1),
            "vs_3_0": ("vs", 3, 0), "ps_2_0": ("ps", 2, 0), "ps_2_a": ("ps", 2, 1),
            "ps_2_b": ("ps", 2, 1), "ps_2_x": ("ps", 2, 1), "ps_3_0": ("ps", 3, 0)}


class Symbol:
    """A named thing: 'global' (a uniform parameter or a static global), 'local', 'param',
    'function' (overload list in `decls`), 'type'."""

    def __init__(self, kind, name, type=None, decl=None, const=False, value=None):
        self.kind = kind
        self.name = name
        self.type = type
        self.decl = decl
        self.const = const
        self.value = value          # compile-time value (static const scalars / arrays)
        self.decls = []

    @property
    def uniform(self):
        return self.kind == "global" and "static" not in self.decl.storage

    def __repr__(self):
        return "Symbol(%s %s: %s)" % (self.kind, self.name, self.type)


class Intrinsic:
    def __init__(self, name, nargs, rule, out_args=()):
        self.name = name
        self.nargs = nargs          # int or tuple of allowed counts
        self.rule = rule
        self.out_args = out_args


class Module:
    """The analysed program: `parameters` (uniform globals in order), `statics`, `functions`
    (name -> [FunctionDecl]), `structs`, `techniques`, `program`."""

    def __init__(self, program):
        self.program = program
        self.parameters = []
        self.statics = []
        self.functions = {}
        self.structs = {}
        self.techniques = []
        self.globals = {}


def _float_like(t):
    return t if t.base in ("float", "half", "double") else t.with_base("float")


class Sema:
    def __init__(self, diags, compatibility=False):
        self.diags = diags
        self.compatibility = compatibility      # D3DXSHADER_ENABLE_BACKWARDS_COMPATIBILITY
        self.scopes = [{}]
        self.types = {}
        self.module = None
        self.func = None
        self.loop_depth = 0

    # ---- scopes ----------------------------------------------------------------------------
    def lookup(self, name):
        for s in reversed(self.scopes):
            if name in s:
                return s[name]
        return None

    def declare(self, sym, loc):
        scope = self.scopes[-1]
        old = scope.get(sym.name)
        if old is not None and not (old.kind == "function" and sym.kind == "function"):
            self.diags.error(loc, "X3003", "redefinition of '%s'" % sym.name)
            return
        scope[sym.name] = sym

    # ---- types -----------------------------------------------------------------------------
    def resolve_type(self, tref, dims=(), loc=None):
        t = self.types.get(tref.name)
        if t is None:
            args = list(tref.args)
            t = T.builtin_type(tref.name, args)
        if t is None:
            self.diags.error(tref.loc, "X3000", "unrecognized identifier '%s'" % tref.name)
            return T.ERROR
        if isinstance(t, T.Numeric) and t.kind == "matrix" and tref.modifiers & {"row_major", "column_major"}:
            t = T.Numeric(t.base, "matrix", t.rows, t.cols, "row_major" in tref.modifiers)
        for d in reversed(list(dims)):
            if d is None:
                n = None
            else:
                n = self.const_int(d)
                if n is None:
                    self.diags.error(d.loc, "X3058", "array dimensions must be literal scalar expressions")
                    return T.ERROR
                if n <= 0:
                    self.diags.error(d.loc, "X3059", "array dimension must be between 1 and 65536")
                    return T.ERROR
            t = T.Array(t, n if n is not None else 0)
        return t

    # ---- constant evaluation ---------------------------------------------------------------
    def const_value(self, e):
        """The compile-time value of an expression (number, bool, or list for arrays/vectors),
        or None."""
        if isinstance(e, A.Literal):
            return e.value if e.kind != "string" else None
        if isinstance(e, A.Ident):
            sym = self.lookup(e.name)
            if sym is not None and sym.kind == "global" and sym.const and sym.value is not None:
                return sym.value
            return None
        if isinstance(e, A.Unary) and e.op in ("-", "+", "!", "~"):
            v = self.const_value(e.operand)
            if isinstance(v, (int, float)):
                return {"-": lambda x: -x, "+": lambda x: x, "!": lambda x: not x,
                        "~": lambda x: ~int(x)}[e.op](v)
            return None
        if isinstance(e, A.Binary):
            a, b = self.const_value(e.left), self.const_value(e.right)
            if not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
                return None
            ints = isinstance(a, int) and isinstance(b, int)
            try:
                return _fold_binary(e.op, a, b, ints)
            except (ZeroDivisionError, ValueError, OverflowError):
                return None
        if isinstance(e, A.Cast):
            v = self.const_value(e.operand)
            if isinstance(v, (int, float)) and e.ctype.name in ("int", "uint"):
                return int(v)
            if isinstance(v, (int, float)) and e.ctype.name in ("float", "half"):
                return float(v)
            return None
        if isinstance(e, A.Ternary):
            c = self.const_value(e.cond)
            if c is None:
                return None
            return self.const_value(e.a if c else e.b)
        return None

    def const_int(self, e):
        self.expr(e)
        v = self.const_value(e)
        if isinstance(v, bool):
            return int(v)
        if isinstance(v, int):
            return v
        if isinstance(v, float) and v == int(v):
            return int(v)
        return None

    # ---- program ---------------------------------------------------------------------------
    def analyze(self, program):
        m = self.module = Module(program)
        for d in program.decls:
            if isinstance(d, A.StructDecl):
                self.struct(d)
            elif isinstance(d, A.Typedef):
                t = self.resolve_type(d.type, d.dims)
                self.types[d.name] = t
            elif isinstance(d, A.VarDecl):
                self.global_var(d)
            elif isinstance(d, A.FunctionDecl):
                self.function_signature(d)
        for d in program.decls:
            if isinstance(d, A.FunctionDecl) and d.body is not None:
                self.function_body(d)
            elif isinstance(d, A.Technique):
                self.technique(d)
        self.check_recursion()
        return m

    def struct(self, d):
        fields = []
        seen = set()
        for mem in d.members:
            t = self.resolve_type(mem.type, mem.dims)
            mem.resolved_type = t
            if mem.name in seen:
                self.diags.error(mem.name_loc, "X3003", "redefinition of '%s'" % mem.name)
            seen.add(mem.name)
            fields.append((mem.name, t, mem.semantic))
        st = T.Struct(d.name, fields)
        self.types[d.name] = st
        self.module.structs[d.name] = st

    def global_var(self, d):
        t = self.resolve_type(d.type, d.dims)
        d.resolved_type = t
        static = "static" in d.storage
        const = "const" in d.storage or "const" in d.type.modifiers
        sym = Symbol("global", d.name, t, d, const=const and static)
        self.annotations(d.annotations)
        if isinstance(d.init, A.SamplerState):
            if not (isinstance(t, T.Object) and t.name.startswith("sampler")):
                self.diags.error(d.init.loc, "X3017", "cannot convert from 'sampler_state' to '%s'" % t)
            for s in d.init.states:
                self.state_value(s)
        elif d.init is not None:
            if isinstance(t, T.Array) and t.n == 0 and isinstance(d.init, A.InitList):
                for it in _leaves(d.init):
                    self.expr(it)
                n = _count_leaves(d.init)
                per = t.elem.components() or 1
                t = d.resolved_type = T.Array(t.elem, max(1, n // per))
                sym.type = t
            self.initializer(d.init, t)
            if sym.const:
                sym.value = self.const_init(d.init, t)
        self.declare(sym, d.name_loc)
        self.module.globals[d.name] = sym
        if static:
            self.module.statics.append(sym)
        else:
            self.module.parameters.append(sym)

    def const_init(self, init, t):
        if isinstance(init, A.InitList):
            vals = []
            for it in init.items:
                v = self.const_init(it, None)
                if v is None:
                    return None
                vals.extend(v if isinstance(v, list) else [v])
            return vals
        return self.const_value(init)

    def initializer(self, init, t):
        if isinstance(init, A.InitList):
            for it in _leaves(init):
                if it.type is None:
                    self.expr(it)
            n = _count_leaves(init)
            want = t.components() if not isinstance(t, T.Error) else n
            if isinstance(t, T.Array) and isinstance(t.elem, T.Object):
                want = t.n          # an array of strings or shaders: one item each
            if n != want:
                self.diags.error(init.loc, "X3017", "initializer does not match type")
            return
        et = self.expr(init)
        self.convert(et, t, init.loc)

    def function_signature(self, d):
        d.resolved_type = self.resolve_type(d.return_type)
        for p in d.params:
            p.resolved_type = self.resolve_type(p.type, p.dims)
        sym = self.scopes[0].get(d.name)
        if sym is None or sym.kind != "function":
            if sym is not None:
                self.diags.error(d.name_loc, "X3003", "redefinition of '%s'" % d.name)
                return
            sym = Symbol("function", d.name)
            self.scopes[0][d.name] = sym
        for old in sym.decls:
            if len(old.params) == len(d.params) and all(
                    a.resolved_type == b.resolved_type for a, b in zip(old.params, d.params)):
                if old.body is not None and d.body is not None:
                    self.diags.error(d.name_loc, "X3003", "redefinition of '%s'" % d.name)
                    return
                if d.body is not None:
                    sym.decls.remove(old)
                    break
                return
        sym.decls.append(d)
        self.module.functions.setdefault(d.name, []).append(d)

    def function_body(self, d):
        self.func = d
        self.calls = set()
        d.callees = self.calls
        self.scopes.append({})
        for p in d.params:
            self.declare(Symbol("param", p.name, p.resolved_type, p, const=False), p.name_loc)
            if p.init is not None:
                self.convert(self.expr(p.init), p.resolved_type, p.init.loc)
        self.block(d.body, new_scope=False)
        self.scopes.pop()
        if not isinstance(d.resolved_type, (T.Void, T.Error)) and not _always_returns(d.body):
            self.diags.error(d.loc, "X3507" if _returns_somewhere(d.body) else "X3080",
                             ("'%s': Not all control paths return a value" if _returns_somewhere(d.body)
                              else "'%s': function must return a value") % d.name)
        self.func = None

    def check_recursion(self):
        funcs = [f for fs in self.module.functions.values() for f in fs if f.body is not None]
        state = {}

        def visit(f, stack):
            state[id(f)] = 1
            for g in getattr(f, "callees", ()):
                if state.get(id(g)) == 1:
                    self.diags.error(g.name_loc, "X3500", "'%s': recursive functions not allowed" % g.name)
                    g.recursive = True
                elif state.get(id(g)) is None:
                    visit(g, stack + [g])
            state[id(f)] = 2

        for f in funcs:
            if state.get(id(f)) is None:
                visit(f, [f])

    # ---- effects ---------------------------------------------------------------------------
    def annotations(self, decls):
        for a in decls:
            a.resolved_type = self.resolve_type(a.type, a.dims)
            if a.init is not None:
                self.initializer(a.init, a.resolved_type)

    def technique(self, t):
        self.module.techniques.append(t)
        self.annotations(t.annotations)
        for p in t.passes:
            self.annotations(p.annotations)
            for s in p.states:
                self.state_value(s)

    def state_value(self, s):
        if s.index is not None:
            self.expr(s.index)
        v = s.value
        if isinstance(v, A.Compile):
            self.compile_ref(v)
        elif isinstance(v, A.AngleRef):
            sym = self.lookup(v.name)
            if sym is None or sym.kind != "global":
                self.diags.error(v.loc, "X3004", "undeclared identifier '%s'" % v.name)
            v.symbol = sym
        elif isinstance(v, A.Ident):
            sym = self.lookup(v.name)
            if sym is not None and sym.kind == "global":
                v.symbol = sym
                v.type = sym.type
        elif isinstance(v, A.InitList):
            for it in _leaves(v):
                self.expr(it, allow_unknown=True)
        elif v is not None:
            self.expr(v, allow_unknown=True)

    def compile_ref(self, c):
        if c.profile.lower() not in PROFILES:
            self.diags.error(c.loc, "X3000", "syntax error: unknown shader profile '%s'" % c.profile)
        sym = self.scopes[0].get(c.entry)
        if sym is None or sym.kind != "function":
            self.diags.error(c.entry_loc, "X3501", "'%s': entrypoint not found" % c.entry)
            return
        for a in c.args:
            self.expr(a)
        c.function = [f for f in sym.decls if f.body is not None]
        c.function = c.function[0] if c.function else None
        if c.function is None:
            self.diags.error(c.entry_loc, "X3501", "'%s': entrypoint not found" % c.entry)

    # ---- statements ------------------------------------------------------------------------
    def block(self, b, new_scope=True):
        if new_scope:
            self.scopes.append({})
        for s in b.stmts:
            self.stmt(s)
        if new_scope:
            self.scopes.pop()

    def stmt(self, s):
        if isinstance(s, A.Block):
            self.block(s)
        elif isinstance(s, A.DeclStmt):
            for d in s.decls:
                t = self.resolve_type(d.type, d.dims)
                if isinstance(t, T.Array) and t.n == 0 and isinstance(d.init, A.InitList):
                    t = T.Array(t.elem, max(1, _count_leaves(d.init) // max(1, t.elem.components())))
                d.resolved_type = t
                if d.init is not None:
                    self.initializer(d.init, t)
                const = "const" in d.storage or "const" in d.type.modifiers
                sym = Symbol("local", d.name, t, d, const=const)
                if "static" in d.storage:
                    sym.kind = "local"
                self.declare(sym, d.name_loc)
        elif isinstance(s, A.ExprStmt):
            self.expr(s.expr)
        elif isinstance(s, A.If):
            self.condition(s.cond)
            self.scoped(s.then)
            if s.else_ is not None:
                self.scoped(s.else_)
        elif isinstance(s, A.For):
            self.scopes.append({})
            if s.init is not None:
                self.stmt(s.init)
            if s.cond is not None:
                self.condition(s.cond)
            if s.step is not None:
                self.expr(s.step)
            self.loop_depth += 1
            self.scoped(s.body)
            self.loop_depth -= 1
            self.scopes.pop()
        elif isinstance(s, A.While):
            self.condition(s.cond)
            self.loop_depth += 1
            self.scoped(s.body)
            self.loop_depth -= 1
        elif isinstance(s, A.DoWhile):
            self.loop_depth += 1
            self.scoped(s.body)
            self.loop_depth -= 1
            self.condition(s.cond)
        elif isinstance(s, (A.Break, A.Continue)):
            if self.loop_depth == 0:
                self.diags.error(s.loc, "X3000", "syntax error: '%s' outside a loop" %
                                 ("break" if isinstance(s, A.Break) else "continue"))
        elif isinstance(s, A.Return):
            rt = self.func.resolved_type if self.func else T.VOID
            if s.value is None:
                if not isinstance(rt, (T.Void, T.Error)):
                    self.diags.error(s.loc, "X3080", "'%s': function must return a value" % self.func.name)
            else:
                vt = self.expr(s.value)
                if isinstance(rt, T.Void):
                    self.diags.error(s.value.loc, "X3079", "'%s': void functions cannot return a value" %
                                     self.func.name)
                else:
                    self.convert(vt, rt, s.value.loc)
        elif isinstance(s, (A.Discard, A.Empty)):
            pass

    def scoped(self, s):
        self.scopes.append({})
        self.stmt(s)
        self.scopes.pop()

    def condition(self, e):
        t = self.expr(e)
        if isinstance(t, T.Error):
            return
        if not t.is_numeric():
            self.diags.error(e.loc, "X3022", "scalar, vector, or matrix expected")
        elif t.components() != 1:
            self.diags.error(e.loc, "X3020", "conditional expression must be a scalar")

    # ---- conversions -----------------------------------------------------------------------
    def convert(self, src, dst, loc, prefix=""):
        """Check an implicit conversion; warn on truncation (X3206), error when impossible."""
        if isinstance(src, T.Error) or isinstance(dst, T.Error):
            return True
        if src == dst:
            return True
        if isinstance(src, T.Numeric) and isinstance(dst, T.Numeric):
            sc, dc = src.components(), dst.components()
            if sc == 1:
                return True
            if src.kind == dst.kind == "vector" or (src.kind in ("vector", "matrix") and dst.kind == "scalar"):
                if dst.kind == "scalar" or dst.cols < src.cols:
                    self.diags.warning(loc, "X3206", prefix + "implicit truncation of vector type")
                    return True
                if dst.cols == src.cols:
                    return True
            elif src.kind == dst.kind == "matrix":
                if dst.rows <= src.rows and dst.cols <= src.cols:
                    if (dst.rows, dst.cols) != (src.rows, src.cols):
                        self.diags.warning(loc, "X3206", prefix + "implicit truncation of vector type")
                    return True
            elif sc == dc and (src.rows == 1 or src.cols == 1 or dst.rows == 1 or dst.cols == 1):
                return True
            self.diags.error(loc, "X3017", "cannot implicitly convert from '%s' to '%s'" % (src, dst))
            return False
        if isinstance(src, T.Object) and isinstance(dst, T.Object):
            if src.name.startswith(dst.name[:7]) or dst.name.startswith(src.name[:7]):
                return True
        self.diags.error(loc, "X3017", "cannot implicitly convert from '%s' to '%s'" % (src, dst))
        return False

    def explicit_convert(self, src, dst, loc):
        if isinstance(src, T.Error) or isinstance(dst, T.Error):
            return
        if src == dst:
            return
        if isinstance(dst, T.Struct):
            if isinstance(src, T.Numeric) and src.components() == 1 and _all_numeric(dst):
                return
            if isinstance(src, T.Numeric) and src.components() == dst.components() and _all_numeric(dst):
                return
        elif isinstance(dst, T.Numeric) and isinstance(src, T.Numeric):
            if src.components() == 1 or dst.components() <= src.components():
                return
        elif isinstance(dst, T.Numeric) and isinstance(src, T.Struct) and _all_numeric(src):
            if dst.components() <= src.components():
                return
        elif isinstance(dst, T.Array) and isinstance(src, T.Numeric) and src.components() == 1:
            return
        self.diags.error(loc, "X3017", "cannot convert from '%s' to '%s'" % (src, dst))

    # ---- expressions -----------------------------------------------------------------------
    def expr(self, e, allow_unknown=False):
        t = self._expr(e, allow_unknown)
        e.type = t
        return t

    def _expr(self, e, allow_unknown=False):
        if isinstance(e, A.Literal):
            return {"float": T.FLOAT, "int": T.INT, "bool": T.BOOL}.get(e.kind, T.Object("string"))
        if isinstance(e, A.Ident):
            sym = self.lookup(e.name)
            if sym is None or sym.kind == "function":
                if allow_unknown:
                    return T.ERROR
                if sym is not None:
                    self.diags.error(e.loc, "X3005", "'%s': identifier represents a function, not a variable"
                                     % e.name)
                else:
                    self.diags.error(e.loc, "X3004", "undeclared identifier '%s'" % e.name)
                return T.ERROR
            e.symbol = sym
            return sym.type
        if isinstance(e, A.Binary):
            return self.binary(e)
        if isinstance(e, A.Unary):
            t = self.expr(e.operand)
            if isinstance(t, T.Error):
                return t
            if not t.is_numeric():
                self.diags.error(e.loc, "X3022", "scalar, vector, or matrix expected")
                return T.ERROR
            if e.op in ("++", "--"):
                self.lvalue(e.operand)
                if t.base == "bool":
                    self.diags.error(e.loc, "X3020", "operator cannot be used with a bool lvalue")
                return t
            if e.op == "!":
                return t.with_base("bool")
            if e.op == "~":
                return t.with_base("int")
            return t.with_base(T.arith_base(t.base))
        if isinstance(e, A.Postfix):
            t = self.expr(e.operand)
            if not isinstance(t, T.Error):
                self.lvalue(e.operand)
                if t.is_numeric() and t.base == "bool":
                    self.diags.error(e.loc, "X3020", "operator cannot be used with a bool lvalue")
            return t
        if isinstance(e, A.Assign):
            tt = self.expr(e.target)
            vt = self.expr(e.value)
            self.lvalue(e.target)
            if e.op == "=":
                self.convert(vt, tt, e.loc)
            else:
                if isinstance(tt, T.Numeric) and isinstance(vt, T.Numeric):
                    self.binary_types(e.op[:-1], tt, vt, e.loc)
                    self.convert(vt, tt, e.loc)
                elif not isinstance(tt, T.Error) and not isinstance(vt, T.Error):
                    self.diags.error(e.loc, "X3020", "type mismatch")
            return tt
        if isinstance(e, A.Ternary):
            self.condition(e.cond) if isinstance(self.expr(e.cond), T.Numeric) and \
                e.cond.type.components() == 1 else None
            ct = e.cond.type
            at, bt = self.expr(e.a), self.expr(e.b)
            if isinstance(at, T.Error) or isinstance(bt, T.Error) or isinstance(ct, T.Error):
                return T.ERROR
            if isinstance(at, T.Numeric) and isinstance(bt, T.Numeric):
                r = self.binary_types("?:", at, bt, e.loc)
                if isinstance(ct, T.Numeric) and ct.components() != 1 and ct.components() != r.components():
                    self.diags.error(e.loc, "X3020", "dimension of conditional does not match value")
                return r
            if at == bt:
                return at
            self.diags.error(e.loc, "X3020", "type mismatch")
            return T.ERROR
        if isinstance(e, A.Comma):
            self.expr(e.left)
            return self.expr(e.right)
        if isinstance(e, A.Call):
            return self.call(e)
        if isinstance(e, A.Constructor):
            return self.constructor(e)
        if isinstance(e, A.Cast):
            st = self.expr(e.operand)
            dt = self.resolve_type(e.ctype, e.dims)
            self.explicit_convert(st, dt, e.loc)
            return dt
        if isinstance(e, A.Member):
            return self.member(e)
        if isinstance(e, A.Index):
            ot = self.expr(e.obj)
            it = self.expr(e.index)
            if isinstance(ot, T.Error):
                return ot
            if not isinstance(it, T.Error) and not (isinstance(it, T.Numeric) and it.components() == 1):
                self.diags.error(e.index.loc, "X3120", "invalid type for index - index must be a scalar")
            if isinstance(ot, T.Array):
                c = self.const_value(e.index)
                if isinstance(c, (int, float)) and not 0 <= int(c) < ot.n:
                    self.diags.error(e.index.loc, "X3504", "array index out of bounds")
                return ot.elem
            if isinstance(ot, T.Numeric) and ot.kind == "vector":
                return T.scalar(ot.base)
            if isinstance(ot, T.Numeric) and ot.kind == "matrix":
                return T.vector(ot.cols, ot.base)
            self.diags.error(e.loc, "X3121", "array, matrix, vector, or indexable object type expected "
                                             "in index expression")
            return T.ERROR
        if isinstance(e, A.InitList):
            for it in e.items:
                self.expr(it)
            self.diags.error(e.loc, "X3000", "syntax error: unexpected token '{'")
            return T.ERROR
        if isinstance(e, A.Compile):
            self.compile_ref(e)
            return T.Object("vertexshader" if e.profile.lower().startswith("vs") else "pixelshader")
        if isinstance(e, A.AngleRef):
            sym = self.lookup(e.name)
            e.symbol = sym
            return sym.type if sym else T.ERROR
        self.diags.error(e.loc, "X3000", "syntax error")
        return T.ERROR

    def lvalue(self, e):
        """Report X3025 unless e can be assigned."""
        if isinstance(e, A.Ident):
            sym = e.symbol
            if sym is None:
                return
            if sym.const:
                self.diags.error(e.loc, "X3025", "l-value specifies const object")
            elif sym.uniform and not self.compatibility:
                # fxc: a uniform global is read-only in the shader unless compatibility mode
                # (D3DXSHADER_ENABLE_BACKWARDS_COMPATIBILITY) makes it a modifiable copy
                self.diags.error(e.loc, "X3025", "global variables are implicitly constant, enable "
                                                 "compatibility mode to allow modification")
            return
        if isinstance(e, A.Member):
            if e.swizzle is not None and len(set(e.swizzle)) != len(e.swizzle):
                self.diags.error(e.loc, "X3025", "l-value specifies const object")
                return
            self.lvalue(e.obj)
            return
        if isinstance(e, A.Index):
            self.lvalue(e.obj)
            return
        if isinstance(e.type, T.Error):
            return
        self.diags.error(e.loc, "X3025", "l-value specifies const object")

    def member(self, e):
        ot = self.expr(e.obj)
        if isinstance(ot, T.Error):
            return ot
        if isinstance(ot, T.Struct):
            f = ot.field(e.name)
            if f is None:
                self.diags.error(e.name_loc, "X3018", "invalid subscript '%s'" % e.name)
                return T.ERROR
            return f[1]
        if isinstance(ot, T.Numeric):
            sw = T.parse_swizzle(e.name, ot)
            if sw is None:
                self.diags.error(e.name_loc, "X3018", "invalid subscript '%s'" % e.name)
                return T.ERROR
            e.swizzle = sw
            if len(sw) == 1:
                return T.scalar(ot.base)
            return T.vector(len(sw), ot.base)
        self.diags.error(e.name_loc, "X3018", "invalid subscript '%s'" % e.name)
        return T.ERROR

    def binary(self, e):
        lt, rt = self.expr(e.left), self.expr(e.right)
        if isinstance(lt, T.Error) or isinstance(rt, T.Error):
            return T.ERROR
        if not lt.is_numeric() or not rt.is_numeric():
            self.diags.error(e.loc, "X3020", "type mismatch")
            return T.ERROR
        r = self.binary_types(e.op, lt, rt, e.loc)
        return r

    def binary_types(self, op, lt, rt, loc):
        if lt.components() == 1 and rt.components() != 1:
            shape = rt
        elif rt.components() == 1:
            shape = lt
        elif lt.kind == rt.kind == "vector":
            shape = lt if lt.cols <= rt.cols else rt
            if lt.cols != rt.cols:
                self.diags.warning(loc, "X3206", "implicit truncation of vector type")
        elif lt.kind == rt.kind == "matrix":
            r, c = min(lt.rows, rt.rows), min(lt.cols, rt.cols)
            shape = T.matrix(r, c, lt.base)
            if (lt.rows, lt.cols) != (rt.rows, rt.cols):
                self.diags.warning(loc, "X3206", "implicit truncation of vector type")
        elif lt.components() == rt.components():
            shape = lt
        else:
            self.diags.error(loc, "X3020", "type mismatch")
            return T.ERROR
        base = T.common_base(lt.base, rt.base)
        if op in ("<", ">", "<=", ">=", "==", "!=", "&&", "||"):
            base = "bool"
        elif op in ("&", "|", "^", "<<", ">>"):
            base = "int" if base in ("bool", "half", "float", "double") else base
        elif op != "?:":
            base = T.arith_base(base)
        return T.Numeric(base, shape.kind, shape.rows, shape.cols)

    def constructor(self, e):
        t = self.resolve_type(e.ctype)
        total = 0
        bad = False
        for a in e.args:
            at = self.expr(a)
            if isinstance(at, T.Error):
                bad = True
            elif not at.is_numeric():
                self.diags.error(a.loc, "X3017", "cannot convert from '%s' to '%s'" % (at, t))
                bad = True
            else:
                total += at.components()
        if isinstance(t, T.Error) or bad:
            return t
        if not isinstance(t, T.Numeric):
            self.diags.error(e.loc, "X3037", "constructors only defined for numeric base types")
            return T.ERROR
        if total != t.components() and not (total == 1 and len(e.args) == 1):
            self.diags.error(e.loc, "X3014", "incorrect number of arguments to numeric-type constructor")
        return t

    def call(self, e):
        argt = [self.expr(a) for a in e.args]
        sym = self.lookup(e.name)
        if sym is not None and sym.kind == "function":
            return self.user_call(e, sym, argt)
        if sym is not None:
            self.diags.error(e.name_loc, "X3005", "'%s': identifier represents a variable, not a function" % e.name)
            return T.ERROR
        intr = INTRINSICS.get(e.name)
        if intr is None:
            self.diags.error(e.name_loc, "X3004", "undeclared identifier '%s'" % e.name)
            return T.ERROR
        if any(isinstance(t, T.Error) for t in argt):
            return T.ERROR
        n = len(e.args)
        counts = intr.nargs if isinstance(intr.nargs, tuple) else (intr.nargs,)
        if n not in counts or not all(t.is_numeric() or isinstance(t, T.Object) for t in argt):
            self.diags.error(e.loc, "X3013", "'%s': no matching %d parameter intrinsic function" % (e.name, n))
            return T.ERROR
        r = intr.rule(self, e, argt)
        if r is None:
            self.diags.error(e.loc, "X3013", "'%s': no matching %d parameter intrinsic function" % (e.name, n))
            return T.ERROR
        e.target = intr
        for i in intr.out_args:
            if i < n:
                self.out_arg(e.args[i])
        return r

    def out_arg(self, a):
        if isinstance(a, (A.Ident, A.Member, A.Index)):
            self.lvalue(a)
        else:
            self.diags.error(a.loc, "X3025", "out parameters require l-value arguments")

    def user_call(self, e, sym, argt):
        n = len(e.args)
        cands = [f for f in sym.decls if len(f.params) == n or
                 (len(f.params) > n and all(p.init is not None for p in f.params[n:]))]
        if any(isinstance(t, T.Error) for t in argt):
            return T.ERROR
        best, best_score = None, None
        for f in cands:
            score = 0
            ok = True
            for p, at in zip(f.params, argt):
                pt = p.resolved_type
                if at == pt:
                    continue
                if _convertible(at, pt):
                    score += 1
                else:
                    ok = False
                    break
            if ok and (best_score is None or score < best_score):
                best, best_score = f, score
        if best is None:
            self.diags.error(e.loc, "X3013", "'%s': no matching %d parameter function" % (e.name, n))
            return T.ERROR
        for p, a, at in zip(best.params, e.args, argt):
            self.convert(at, p.resolved_type, a.loc, prefix="'%s': " % e.name)
            if "out" in p.qualifiers or "inout" in p.qualifiers:
                self.out_arg(a)
        e.target = best
        if self.func is not None:
            self.calls.add(best)
        return best.resolved_type


def _convertible(src, dst):
    if isinstance(src, T.Numeric) and isinstance(dst, T.Numeric):
        if src.components() == 1:
            return True
        if src.kind == dst.kind == "vector":
            return dst.cols <= src.cols
        if dst.kind == "scalar":
            return True
        if src.kind == dst.kind == "matrix":
            return dst.rows <= src.rows and dst.cols <= src.cols
        return src.components() == dst.components()
    return src == dst


def _all_numeric(t):
    if isinstance(t, T.Numeric):
        return True
    if isinstance(t, T.Struct):
        return all(_all_numeric(ft) for _, ft, _ in t.fields)
    if isinstance(t, T.Array):
        return _all_numeric(t.elem)
    return False


def _leaves(init):
    for it in init.items:
        if isinstance(it, A.InitList):
            yield from _leaves(it)
        else:
            yield it


def _count_leaves(init):
    n = 0
    for it in _leaves(init):
        t = it.type
        n += t.components() if isinstance(t, T.Numeric) else 1
    return n


def _always_returns(s):
    if isinstance(s, A.Return) or isinstance(s, A.Discard):
        return True
    if isinstance(s, A.Block):
        return any(_always_returns(x) for x in s.stmts)
    if isinstance(s, A.If):
        return s.else_ is not None and _always_returns(s.then) and _always_returns(s.else_)
    return False


def _returns_somewhere(s):
    return any(isinstance(n, A.Return) and n.value is not None for n in A.walk(s))


def _fold_binary(op, a, b, ints):
    if op == "+":
        return a + b
    if op == "-":
        return a - b
    if op == "*":
        return a * b
    if op == "/":
        return int(a / b) if ints else a / b
    if op == "%":
        return (a - int(a / b) * b) if ints else math.fmod(a, b)
    if op in ("<", ">", "<=", ">=", "==", "!="):
        return {"<": a < b, ">": a > b, "<=": a <= b, ">=": a >= b, "==": a == b, "!=": a != b}[op]
    if op == "&&":
        return bool(a) and bool(b)
    if op == "||":
        return bool(a) or bool(b)
    ia, ib = int(a), int(b)
    return {"&": ia & ib, "|": ia | ib, "^": ia ^ ib, "<<": ia << ib, ">>": ia >> ib}[op]


# ---- intrinsics ------------------------------------------------------------------------------
def _same(sema, e, ts):
    """All arguments combined like a component-wise binary operator; float result."""
    r = ts[0]
    for t in ts[1:]:
        r = sema.binary_types("+", r, t, e.loc)
        if isinstance(r, T.Error):
            return None
    return _float_like(r)


def _keep(sema, e, ts):
    return _float_like(ts[0])


def _keep_any(sema, e, ts):
    t = ts[0]
    return t.with_base("int") if t.base == "bool" else t


def _to_scalar(sema, e, ts):
    return T.FLOAT


def _bool_scalar(sema, e, ts):
    return T.BOOL


def _vec_same(sema, e, ts):
    if not all(t.kind in ("vector", "scalar") for t in ts):
        return None
    r = _same(sema, e, ts)
    return r


def _dot(sema, e, ts):
    if not all(t.kind in ("vector", "scalar") for t in ts):
        return None
    r = sema.binary_types("*", ts[0], ts[1], e.loc)
    if isinstance(r, T.Error):
        return None
    return T.scalar(r.base)


def _len(sema, e, ts):
    if ts[0].kind == "matrix":
        return None
    return T.FLOAT


def _distance(sema, e, ts):
    if not all(t.kind in ("vector", "scalar") for t in ts):
        return None
    r = sema.binary_types("-", ts[0], ts[1], e.loc)
    return None if isinstance(r, T.Error) else T.FLOAT


def _cross(sema, e, ts):
    if all(t.kind == "vector" and t.cols == 3 for t in ts):
        return T.vector(3)
    return None


def _mul(sema, e, ts):
    a, b = ts
    if a.components() == 1 or b.components() == 1:
        return _float_like(sema.binary_types("*", a, b, e.loc))
    base = T.common_base(a.base, b.base)
    base = T.arith_base(base)
    if a.kind == "vector" and b.kind == "vector":
        if a.cols != b.cols:
            sema.diags.warning(e.loc, "X3206", "implicit truncation of vector type")
        return T.scalar(base)
    if a.kind == "vector" and b.kind == "matrix":
        if a.cols != b.rows:
            sema.diags.warning(e.loc, "X3206", "implicit truncation of vector type")
        return T.vector(b.cols, base)
    if a.kind == "matrix" and b.kind == "vector":
        if a.cols != b.cols:
            sema.diags.warning(e.loc, "X3206", "implicit truncation of vector type")
        return T.vector(a.rows, base)
    if a.kind == "matrix" and b.kind == "matrix":
        if a.cols != b.rows:
            sema.diags.warning(e.loc, "X3206", "implicit truncation of vector type")
        return T.Numeric(base, "matrix", a.rows, b.cols)
    return None


def _transpose(sema, e, ts):
    t = ts[0]
    if t.kind != "matrix":
        return t
    return T.Numeric(t.base, "matrix", t.cols, t.rows)


def _determinant(sema, e, ts):
    t = ts[0]
    if t.kind == "matrix" and t.rows == t.cols:
        return T.FLOAT
    if t.kind == "scalar":
        return T.FLOAT
    return None


def _lit(sema, e, ts):
    if all(t.components() == 1 for t in ts):
        return T.vector(4)
    return None


def _sincos(sema, e, ts):
    sema.convert(ts[0], ts[1], e.args[1].loc)
    sema.convert(ts[0], ts[2], e.args[2].loc)
    return T.VOID


def _modf(sema, e, ts):
    sema.convert(ts[0], ts[1], e.args[1].loc)
    return _float_like(ts[0])


def _sign(sema, e, ts):
    return ts[0].with_base("int")


def _tex(n):
    def rule(sema, e, ts):
        s, c = ts[0], ts[1:]
        if not isinstance(s, T.Object) or not s.name.startswith("sampler"):
            return None
        if not all(isinstance(t, T.Numeric) for t in c):
            return None
        return T.vector(4)
    return rule


INTRINSICS = {}


def _reg(names, nargs, rule, out_args=()):
    for n in names.split():
        INTRINSICS[n] = Intrinsic(n, nargs, rule, out_args)


_reg("abs", 1, _keep_any)
_reg("acos asin atan ceil cos cosh degrees exp exp2 floor frac log log2 log10 radians round rsqrt "
     "saturate sin sinh sqrt tan tanh trunc ddx ddy fwidth", 1, _keep)
_reg("atan2 fmod pow step ldexp", 2, _same)
_reg("max min", 2, lambda s, e, ts: (lambda r: None if r is None else
                                      (r if T.BASE_RANK[r.base] < 3 else _float_like(r)))
     (s.binary_types("+", ts[0], ts[1], e.loc) if not isinstance(
         s.binary_types("+", ts[0], ts[1], e.loc), T.Error) else None))
_reg("clamp lerp smoothstep", 3, _same)
_reg("all any", 1, _bool_scalar)
_reg("cross", 2, _cross)
_reg("dot", 2, _dot)
_reg("distance", 2, _distance)
_reg("length", 1, _len)
_reg("normalize", 1, lambda s, e, ts: None if ts[0].kind == "matrix" else _float_like(ts[0]))
_reg("reflect", 2, _vec_same)
_reg("refract", 3, lambda s, e, ts: _float_like(ts[0]) if ts[2].components() == 1 else None)
_reg("faceforward", 3, _vec_same)
_reg("mul", 2, _mul)
_reg("transpose", 1, _transpose)
_reg("determinant", 1, _determinant)
_reg("lit", 3, _lit)
_reg("sincos", 3, _sincos, out_args=(1, 2))
_reg("modf", 2, _modf, out_args=(1,))
_reg("sign", 1, _sign)
_reg("isnan isinf isfinite", 1, lambda s, e, ts: ts[0].with_base("bool"))
_reg("noise", 1, _to_scalar)
_reg("tex1D tex2D tex3D texCUBE tex1Dproj tex2Dproj tex3Dproj texCUBEproj tex1Dbias tex2Dbias "
     "tex3Dbias texCUBEbias tex1Dlod tex2Dlod tex3Dlod texCUBElod", 2, _tex(2))
_reg("tex1Dgrad tex2Dgrad tex3Dgrad texCUBEgrad", 4, _tex(4))
_reg("clip", 1, lambda s, e, ts: T.VOID)


def analyze(program, diags, flags=0):
    return Sema(diags, bool(flags & lib.D3DXSHADER_ENABLE_BACKWARDS_COMPATIBILITY)).analyze(program)


# ---- entry points ----------------------------------------------------------------------------
_VS_IN = {"POSITION", "BLENDWEIGHT", "BLENDINDICES", "NORMAL", "PSIZE", "TEXCOORD", "TANGENT",
          "BINORMAL", "TESSFACTOR", "POSITIONT", "COLOR", "FOG", "DEPTH", "SAMPLE"}


def split_semantic(sem):
    """'TEXCOORD1' -> ('TEXCOORD', 1); case-insensitive."""
    s = sem.upper()
    i = len(s)
    while i > 0 and s[i - 1].isdigit():
        i -= 1
    name, idx = s[:i], s[i:]
    return name, int(idx) if idx else 0


def legal_semantic(profile, direction, sem):
    stage, major, minor = PROFILES[profile]
    name, idx = split_semantic(sem)
    if stage == "vs" and direction == "in":
        return name in _VS_IN and idx < 16
    if stage == "vs":
        if major >= 3:
            return name in _VS_IN and idx < 16
        return ((name == "POSITION" and idx == 0) or (name == "PSIZE" and idx == 0) or
                (name == "FOG" and idx == 0) or (name == "COLOR" and idx < 2) or
                (name == "TEXCOORD" and idx < 8))
    if direction == "in":
        if major >= 3:
            return (name in _VS_IN - {"POSITION", "POSITIONT"} and idx < 16) or name in ("VPOS", "VFACE")
        return (name == "COLOR" and idx < 2) or (name == "TEXCOORD" and idx < 8)
    return (name == "COLOR" and idx < 4) or (name == "DEPTH" and idx == 0)


def entry_signature(func):
    """[(direction, semantic, path, type, loc)] of an entry point's varyings; path is how the
    value is reached: ('param', i, member names...) or ('return', member names...)."""
    out = []

    def add(direction, t, sem, path, loc, missing):
        if isinstance(t, T.Struct):
            for fname, ft, fsem in t.fields:
                add(direction, ft, fsem or sem, path + (fname,), loc, missing)
            return
        out.append((direction, sem, path, t, loc, missing))

    for i, p in enumerate(func.params):
        if "uniform" in p.qualifiers:
            continue
        if "out" in p.qualifiers:
            dirs = ["out"]
        elif "inout" in p.qualifiers:
            dirs = ["in", "out"]
        else:
            dirs = ["in"]
        for d in dirs:
            add(d, p.resolved_type, p.semantic, ("param", i), p.name_loc, p.name)
    if not isinstance(func.resolved_type, T.Void):
        add("out", func.resolved_type, func.semantic, ("return",), func.name_loc, None)
    return out


def check_entry(module, name, profile, diags, loc=None):
    """Check entry point `name` for `profile`; returns the FunctionDecl or None."""
    if profile not in PROFILES:
        diags.error(loc, "X3000", "unknown profile '%s'" % profile)
        return None
    funcs = [f for f in module.functions.get(name, []) if f.body is not None]
    if not funcs:
        diags.error(loc, "X3501", "'%s': entrypoint not found" % name)
        return None
    if len(funcs) > 1:
        diags.error(funcs[1].name_loc, "X3003", "'%s': entry point has several overloads" % name)
        return None
    f = funcs[0]
    if getattr(f, "recursive", False) or _reaches_recursion(f):
        return None
    stage = PROFILES[profile][0]
    ok = True
    seen = {}
    for direction, sem, path, t, ploc, pname in entry_signature(f):
        if sem is None:
            if path[0] == "return":
                diags.error(f.name_loc, "X3503", "'%s': function return value missing semantics" % name)
            else:
                diags.error(ploc, "X3502", "'%s': input parameter '%s' missing semantics" % (name, pname))
            ok = False
            continue
        if not legal_semantic(profile, direction, sem):
            diags.error(ploc, "X4502", "invalid %s %s semantic '%s'" % (
                profile, "input" if direction == "in" else "output", sem))
            ok = False
            continue
        key = (direction,) + split_semantic(sem)
        if key in seen:
            diags.error(ploc, "X4502", "two %ss with semantic '%s'" % (
                "input" if direction == "in" else "output", sem))
            ok = False
        seen[key] = True
        if not isinstance(t, T.Numeric):
            diags.error(ploc, "X4502", "semantic '%s' needs a numeric type, not '%s'" % (sem, t))
            ok = False
    if ok and stage == "vs" and ("out", "POSITION", 0) not in seen:
        diags.error(f.name_loc, "X4541", "vertex shader must minimally write all four components of POSITION")
        ok = False
    return f if ok else None


def _reaches_recursion(f, seen=None):
    seen = seen or set()
    if id(f) in seen:
        return False
    seen.add(id(f))
    for g in getattr(f, "callees", ()):
        if getattr(g, "recursive", False) or _reaches_recursion(g, seen):
            return True
    return False
