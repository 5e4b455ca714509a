"""Random-program fuzzing of the HLSL compiler (d3d9emu/hlsl/).

Each seed makes a well-typed HLSL program: local variables of float..float4, expressions over
the inputs, uniforms, literals and the compiler's intrinsics, swizzles, write masks, compound
assignments, constructors, implicit truncation, a helper function, per-lane if/else and ?:,
constant-bound for loops and, where the profile has static flow control, an `if` on a uniform
bool and a `for` counted by a uniform int. The program is compiled for a profile and run over
32 lanes on the reference device's shader executor; the result is compared with a direct numpy
float64 evaluation of the program's tree (written here, independently of the compiler's
lowering), and so is its result on the C shader VM (d3d9emu/vm, the C device's engine, in
float32). The evaluation carries a first-order error bound: the compiler's sin/cos polynomial,
float32 constant folding and the float32 inputs bound how far an exact answer may be; lanes
where a discontinuous function (floor, frac, step, a comparison) is within that bound of its
jump are left out.

    python tools/hlsl_fuzz.py                      # 500 seeds on every profile
    python tools/hlsl_fuzz.py --seeds 0:5000 --profiles ps_2_0 vs_2_0
    python tools/hlsl_fuzz.py --seed 123 --show   # print one program and its result

The test suite runs a short seeded sample (tests/hlsl/test_fuzz.py).
"""
import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "tests", "hlsl"))

PROFILES = ["vs_2_0", "vs_3_0", "ps_2_0", "ps_2_x", "ps_3_0"]
ENGINES = ("ref", "vm")        # REF's executor (float64) and the C shader VM (float32)
STATIC_FLOW = {"vs_2_0", "vs_3_0", "ps_2_x", "ps_3_0"}
LANES = 32
F32 = float(np.finfo(np.float32).eps)          # 2^-23
TRIG = 3e-5                                    # the sin/cos polynomial (docs/hlsl.md)
COMP = "xyzw"


def f32(v):
    return np.float32(v).astype(np.float64)


def tname(n):
    return "float" if n == 1 else "float%d" % n


# ================================================================ values with error bounds
class Val:
    """A value over the lanes: v (L, n) float64, e (L, n) absolute error bound, ok (L,) lanes
    whose value is decided (no discontinuity within the bound)."""

    def __init__(self, v, e, ok):
        self.v = np.asarray(v, np.float64)
        self.e = np.broadcast_to(np.asarray(e, np.float64), self.v.shape).copy()
        self.ok = ok

    @property
    def n(self):
        return self.v.shape[1]

    def cols(self, idx):
        return Val(self.v[:, idx], self.e[:, idx], self.ok)


def ok_all(*vals):
    ok = np.ones(LANES, bool)
    for x in vals:
        ok &= x.ok
    return ok


def widen(x, n):
    """A scalar broadcast to n components, or a vector truncated to n (HLSL's conversions)."""
    if x.n == n:
        return x
    if x.n == 1:
        return Val(np.repeat(x.v, n, 1), np.repeat(x.e, n, 1), x.ok)
    return x.cols(list(range(n)))


def rounding(v):
    """What float32 arithmetic (constant folding, the inputs) may add to a result."""
    return np.abs(v) * F32


# ================================================================ expression tree
class Node:
    """kind, n (components), children, and per kind: name (var / function), value (literal),
    swz (swizzle), op."""

    def __init__(self, kind, n, children=(), **kw):
        self.kind, self.n, self.children = kind, n, list(children)
        self.__dict__.update(kw)


def hlsl(e):
    k = e.kind
    c = [hlsl(x) for x in e.children]
    if k == "var":
        return e.name
    if k == "lit":
        vals = ", ".join("%.6g" % v for v in e.value)
        return vals if e.n == 1 else "%s(%s)" % (tname(e.n), vals)
    if k == "swz":
        return "(%s).%s" % (c[0], "".join(COMP[i] for i in e.swz))
    if k == "neg":
        return "(-(%s))" % c[0]
    if k == "bin":
        return "(%s %s %s)" % (c[0], e.op, c[1])
    if k == "call" and e.name == "mul":
        return "mul(%s, %s)" % (c[0], e.matname)
    if k == "call":
        return "%s(%s)" % (e.name, ", ".join(c))
    if k == "ctor":
        return "%s(%s)" % (tname(e.n), ", ".join(c))
    if k == "cast":
        return "((%s)%s)" % (tname(e.n), c[0])
    if k == "select":
        return "((%s) ? %s : %s)" % (c[0], c[1], c[2])
    if k == "cmp":
        return "(%s %s %s)" % (c[0], e.op, c[1])
    if k == "guard":      # a positive denominator / argument: abs(e) + m
        return "(abs(%s) + %.6g)" % (c[0], e.value)
    raise ValueError(k)


def _jump_ok(dist, err, ok):
    """Lanes where a discontinuity at distance `dist` cannot be crossed by the error."""
    return ok & (np.abs(dist) > 4 * err + 1e-6).all(1)


def evaluate(e, env):
    k = e.kind
    if k == "var":
        return env[e.name]
    if k == "lit":
        v = np.tile(f32(np.array(e.value)), (LANES, 1))
        return Val(v, 0.0, np.ones(LANES, bool))
    args = [evaluate(x, env) for x in e.children]
    if k == "swz":
        return args[0].cols(list(e.swz))
    if k == "neg":
        a = args[0]
        return Val(-a.v, a.e, a.ok)
    if k == "guard":
        a = args[0]
        v = np.abs(a.v) + f32(e.value)
        return Val(v, a.e + rounding(v), a.ok)
    if k == "cast":
        return widen(args[0], e.n)
    if k == "ctor":
        return Val(np.concatenate([a.v for a in args], 1), np.concatenate([a.e for a in args], 1), ok_all(*args))
    if k == "bin":
        a, b = args
        n = e.n
        a, b = widen(a, n), widen(b, n)
        ok = ok_all(a, b)
        if e.op == "+":
            v, err = a.v + b.v, a.e + b.e
        elif e.op == "-":
            v, err = a.v - b.v, a.e + b.e
        elif e.op == "*":
            v, err = a.v * b.v, np.abs(a.v) * b.e + np.abs(b.v) * a.e + a.e * b.e
        elif e.op == "/":           # b is guarded: >= its margin
            v = a.v / b.v
            err = (a.e + np.abs(v) * b.e) / np.maximum(np.abs(b.v) - b.e, 1e-3)
        else:
            raise ValueError(e.op)
        return Val(v, err + rounding(v) + np.abs(a.v) * F32 + np.abs(b.v) * F32, ok)
    if k == "cmp":
        a, b = args
        n = e.n
        a, b = widen(a, max(a.n, b.n)), widen(b, max(a.n, b.n))
        d = a.v - b.v
        ok = _jump_ok(d, a.e + b.e, ok_all(a, b))
        op = e.op
        r = {"<": d < 0, "<=": d <= 0, ">": d > 0, ">=": d >= 0}[op]
        return Val(r.astype(np.float64)[:, :n], 0.0, ok)
    if k == "select":
        c, a, b = args
        n = e.n
        a, b = widen(a, n), widen(b, n)
        cond = widen(c, n).v != 0
        return Val(np.where(cond, a.v, b.v), np.where(cond, a.e, b.e), ok_all(c, a, b))
    if k == "call" and e.name == "helper":
        return env["__helper__"](*args)
    if k == "call":
        return CALLS[e.name](e, *args)
    raise ValueError(k)


def _unary(fn, dfn, extra=lambda v, a: 0.0):
    def call(e, a):
        v = fn(a.v)
        return Val(v, np.abs(dfn(a.v)) * a.e + extra(v, a) + rounding(v), a.ok)
    return call


def _sin(e, a):
    v = np.sin(a.v)
    return Val(v, a.e + TRIG + np.abs(a.v) * 2e-7, a.ok)


def _cos(e, a):
    v = np.cos(a.v)
    return Val(v, a.e + TRIG + np.abs(a.v) * 2e-7, a.ok)


def _frac(e, a):
    v = a.v - np.floor(a.v)
    return Val(v, a.e + 2 * rounding(a.v) + 1e-7, _jump_ok(a.v - np.round(a.v), a.e + rounding(a.v), a.ok))


def _floor(e, a):
    return Val(np.floor(a.v), 0.0, _jump_ok(a.v - np.round(a.v), a.e + rounding(a.v), a.ok))


def _ceil(e, a):
    return Val(np.ceil(a.v), 0.0, _jump_ok(a.v - np.round(a.v), a.e + rounding(a.v), a.ok))


def _step(e, a, b):
    n = e.n
    a, b = widen(a, n), widen(b, n)
    return Val((b.v >= a.v) * 1.0, 0.0, _jump_ok(b.v - a.v, a.e + b.e, ok_all(a, b)))


def _minmax(fn):
    def call(e, a, b):
        n = e.n
        a, b = widen(a, n), widen(b, n)
        return Val(fn(a.v, b.v), np.maximum(a.e, b.e), ok_all(a, b))
    return call


def _clamp(e, x, lo, hi):
    n = e.n
    x = widen(x, n)
    v = np.clip(x.v, lo.v[:, :1] if lo.n == 1 else lo.v, hi.v[:, :1] if hi.n == 1 else hi.v)
    return Val(v, x.e, x.ok)


def _saturate(e, a):
    return Val(np.clip(a.v, 0, 1), a.e, a.ok)


def _abs(e, a):
    return Val(np.abs(a.v), a.e, a.ok)


def _lerp(e, a, b, t):
    n = e.n
    a, b, t = widen(a, n), widen(b, n), widen(t, n)
    v = a.v + t.v * (b.v - a.v)
    err = a.e + np.abs(t.v) * (a.e + b.e) + np.abs(b.v - a.v) * t.e
    return Val(v, err + rounding(v) + 2 * F32 * (np.abs(a.v) + np.abs(b.v)), ok_all(a, b, t))


def _dot(e, a, b):
    v = (a.v * b.v).sum(1, keepdims=True)
    err = (np.abs(a.v) * b.e + np.abs(b.v) * a.e).sum(1, keepdims=True)
    return Val(v, err + F32 * (np.abs(a.v * b.v)).sum(1, keepdims=True) * 4, ok_all(a, b))


def _length(e, a):
    v = np.linalg.norm(a.v, axis=1, keepdims=True)
    return Val(v, a.e.sum(1, keepdims=True) + rounding(v) * 4, a.ok)


def _normalize(e, a):     # a is guarded away from 0 by construction (+ a constant vector)
    ln = np.linalg.norm(a.v, axis=1, keepdims=True)
    v = a.v / ln
    err = 2 * a.e.sum(1, keepdims=True) / np.maximum(ln - a.e.sum(1, keepdims=True), 1e-3) + 8 * F32
    return Val(v, np.broadcast_to(err, v.shape), a.ok)


def _cross(e, a, b):
    v = np.cross(a.v, b.v)
    err = (np.abs(a.v).sum(1, keepdims=True) * b.e.sum(1, keepdims=True) +
           np.abs(b.v).sum(1, keepdims=True) * a.e.sum(1, keepdims=True))
    return Val(v, np.broadcast_to(err, v.shape) + 4 * F32 * np.abs(a.v).sum(1, keepdims=True) *
               np.abs(b.v).sum(1, keepdims=True), ok_all(a, b))


def _pow(e, a, b):        # a guarded (> 0), b clamped to [-2, 2]
    n = e.n
    a, b = widen(a, n), widen(b, n)
    v = a.v ** b.v
    err = np.abs(v) * (np.abs(b.v) * a.e / a.v + np.abs(np.log(a.v)) * b.e + 1e-6)
    return Val(v, err + rounding(v), ok_all(a, b))


def _exp2(e, a):
    v = np.exp2(a.v)
    return Val(v, v * (np.log(2) * a.e + 1e-6) + rounding(v), a.ok)


def _log2(e, a):           # guarded
    v = np.log2(a.v)
    return Val(v, a.e / (a.v * np.log(2)) + 1e-6 + rounding(v), a.ok)


def _sqrt(e, a):           # guarded
    v = np.sqrt(a.v)
    return Val(v, a.e / (2 * v) + rounding(v), a.ok)


def _rsqrt(e, a):          # guarded
    v = 1 / np.sqrt(a.v)
    return Val(v, 0.5 * v / a.v * a.e + rounding(v), a.ok)


def _mulmat(e, a):         # a (L, 4) times the uniform matrix (4 x n)
    mat = e.matrix
    v = a.v @ mat
    err = a.e @ np.abs(mat) + F32 * (np.abs(a.v) @ np.abs(mat)) * 4
    return Val(v, err, a.ok)


CALLS = {
    "sin": _sin, "cos": _cos, "frac": _frac, "floor": _floor, "ceil": _ceil, "step": _step,
    "min": _minmax(np.minimum), "max": _minmax(np.maximum), "clamp": _clamp, "saturate": _saturate,
    "abs": _abs, "lerp": _lerp, "dot": _dot, "length": _length, "normalize": _normalize, "cross": _cross,
    "pow": _pow, "exp2": _exp2, "log2": _log2, "sqrt": _sqrt, "rsqrt": _rsqrt, "mul": _mulmat,
}


# ================================================================ the generator
class Gen:
    def __init__(self, seed, profile):
        self.rng = np.random.default_rng(seed)
        self.profile = profile
        self.static_flow = profile in STATIC_FLOW
        self.budget = 26 if profile == "ps_2_0" else 60      # rough instruction budget
        self.cost = 0
        self.locals = {}          # name -> n
        self.counter = 0
        self.loop_vars = []       # names of unrolled loop counters in scope (float)
        self.in_helper = False

    def r(self, k):
        return int(self.rng.integers(k))

    def chance(self, p):
        return self.rng.random() < p

    def pick(self, seq):
        return seq[self.r(len(seq))]

    # ---- expressions -------------------------------------------------------------------
    def leaf(self, n):
        if self.in_helper:            # the helper sees its parameters, the uniforms and literals
            kind = self.pick(["param", "uniform", "lit"])
            if kind == "param":
                return self.fit(Node("var", 3, name=self.pick(["p", "q"])), n)
        else:
            opts = ["input", "uniform", "lit"] + (["local"] if self.locals else []) + (
                ["loop"] if self.loop_vars else [])
            kind = self.pick(opts)
        if kind == "lit":
            return Node("lit", n, value=[round(float(self.rng.uniform(-2, 2)), 3) for _ in range(n)])
        if kind == "loop":
            return self.fit(Node("var", 1, name=self.pick(self.loop_vars)), n)
        if kind == "local":
            name = self.pick(sorted(self.locals))
            return self.fit(Node("var", self.locals[name], name=name), n)
        name = self.pick(["a", "b", "c"]) if kind == "input" else self.pick(["u0", "u1"])
        return self.fit(Node("var", 4, name=name), n)

    def fit(self, e, n):
        """e as n components: a swizzle (any order, repeats allowed), a scalar broadcast or an
        explicit cast."""
        if e.n == n and not self.chance(0.3):
            return e
        if e.n == 1 and n > 1:
            return Node("cast", n, [e]) if self.chance(0.5) else Node("swz", n, [e], swz=[0] * n)
        return Node("swz", n, [e], swz=[self.r(e.n) for _ in range(n)])

    def expr(self, n, depth):
        self.cost += 1
        if depth <= 0 or self.cost > self.budget or self.chance(0.25):
            return self.leaf(n)
        d = depth - 1
        choice = self.r(16)
        if choice <= 3:
            op = self.pick(["+", "-", "*", "*", "/"])
            if op == "/":
                return Node("bin", n, [self.expr(n, d), Node("guard", n, [self.expr(n, d)], value=0.5)], op="/")
            a = self.expr(n, d)
            b = self.expr(1 if self.chance(0.2) else n, d)
            if self.chance(0.5):
                a, b = b, a
            return Node("bin", n, [a, b], op=op)
        if choice == 4:
            return Node("neg", n, [self.expr(n, d)])
        if choice == 5:
            name = self.pick(["sin", "cos", "abs", "saturate", "frac", "floor", "ceil"])
            self.cost += 5 if name in ("sin", "cos") else 0
            return Node("call", n, [self.expr(n, d)], name=name)
        if choice == 6:
            name = self.pick(["sqrt", "rsqrt", "log2"])
            return Node("call", n, [Node("guard", n, [self.expr(n, d)], value=0.25)], name=name)
        if choice == 7:
            lim = Node("lit", 1, value=[3.0])
            nlim = Node("lit", 1, value=[-3.0])
            return Node("call", n, [Node("call", n, [self.expr(n, d), nlim, lim], name="clamp")], name="exp2")
        if choice == 8:
            base = Node("guard", n, [self.expr(n, d)], value=0.25)
            ex = Node("call", n, [self.expr(n, d), Node("lit", 1, value=[-2.0]), Node("lit", 1, value=[2.0])],
                      name="clamp")
            return Node("call", n, [base, ex], name="pow")
        if choice == 9:
            name = self.pick(["min", "max", "step", "lerp"])
            args = [self.expr(n, d), self.expr(n, d)] + ([self.expr(1 if self.chance(0.5) else n, d)]
                                                          if name == "lerp" else [])
            return Node("call", n, args, name=name)
        if choice == 10 and n == 1:
            k = 2 + self.r(3)
            name = self.pick(["dot", "length"])
            args = [self.expr(k, d)] + ([self.expr(k, d)] if name == "dot" else [])
            return Node("call", 1, args, name=name)
        if choice == 11 and n > 1:
            if n == 3 and self.chance(0.4):
                return Node("call", 3, [self.expr(3, d), self.expr(3, d)], name="cross")
            off = Node("lit", n, value=[0.5 + 0.25 * i for i in range(n)])
            inner = Node("bin", n, [Node("call", n, [self.expr(n, d)], name="saturate"), off], op="+")
            return Node("call", n, [inner], name="normalize")
        if choice == 12:
            cmp = Node("cmp", 1, [self.expr(1, d), self.expr(1, d)], op=self.pick(["<", "<=", ">", ">="]))
            return Node("select", n, [cmp, self.expr(n, d), self.expr(n, d)])
        if choice == 13 and n > 1:
            parts, left = [], n
            while left:
                k = 1 + self.r(left)
                parts.append(self.expr(k, d))
                left -= k
            return Node("ctor", n, parts)
        if choice == 14:
            wide = min(4, n + 1 + self.r(4 - n)) if n < 4 else 4
            return Node("cast", n, [self.expr(wide, d)]) if wide > n else self.expr(n, d)
        if choice == 15 and n <= 4:
            mat = np.round(self.rng.uniform(-1, 1, (4, n)), 3)
            return Node("call", n, [self.expr(4, d)], name="mul", matrix=f32(mat), matname=self.new_matrix(mat))
        return self.expr(n, d)

    def new_matrix(self, mat):
        name = "gM%d" % len(self.matrices)
        self.matrices.append((name, mat))
        return name

    # ---- statements --------------------------------------------------------------------
    def new_local(self, n):
        self.counter += 1
        return "t%d" % self.counter

    def statements(self, count, depth):
        out = []
        for _ in range(count):
            if self.cost > self.budget:
                break
            k = self.r(10)
            if k <= 3 or not self.locals:
                n = 1 + self.r(4)
                name = self.new_local(n)
                out.append(("decl", name, n, self.expr(n, 3)))
                self.locals[name] = n
            elif k <= 5:
                name = self.pick(sorted(self.locals))
                n = self.locals[name]
                mask = sorted(set(self.r(n) for _ in range(1 + self.r(n))))
                if self.chance(0.3):
                    self.rng.shuffle(mask)
                op = self.pick(["=", "=", "+=", "-=", "*="])
                out.append(("assign", name, mask, op, self.expr(len(mask), 3)))
            elif k == 6 and depth > 0:
                cond = Node("cmp", 1, [self.expr(1, 2), self.expr(1, 2)], op=self.pick(["<", ">=", ">"]))
                saved = dict(self.locals)
                then = self.statements(1 + self.r(2), depth - 1)
                self.locals = dict(saved)
                other = self.statements(self.r(2), depth - 1)
                self.locals = saved
                out.append(("if", cond, then, other))
            elif k == 7 and depth > 0:
                trips = 1 + self.r(3)
                var = "i%d" % self.counter
                self.counter += 1
                target = self.pick(sorted(self.locals))
                self.loop_vars.append(var)
                body = self.expr(self.locals[target], 2)
                self.loop_vars.pop()
                out.append(("for", var, trips, target, body))
            elif k == 8 and depth > 0 and self.static_flow:
                saved = dict(self.locals)
                then = self.statements(1 + self.r(2), depth - 1)
                self.locals = saved
                out.append(("static_if", then))
            elif k == 9 and depth > 0 and self.static_flow:
                target = self.pick(sorted(self.locals))
                self.counter += 1
                out.append(("static_for", "k%d" % self.counter, target, self.expr(self.locals[target], 2)))
            else:
                name = self.pick(sorted(self.locals))
                out.append(("assign", name, list(range(self.locals[name])), "=",
                            Node("call", self.locals[name], [Node("var", self.locals[name], name=name),
                                                             self.expr(self.locals[name], 2)], name="helper")
                            if self.locals[name] == 3 else self.expr(self.locals[name], 2)))
        return out

    def program(self):
        self.matrices = []
        self.in_helper = True
        self.helper = self.expr(3, 2)           # float3 helper(float3 p, float3 q): its body
        self.in_helper = False
        self.locals = {}
        body = self.statements(3 + self.r(4), 2)
        parts = [self.expr(4, 2)] + [Node("var", n, name=v) for v, n in sorted(self.locals.items())]
        result = parts[0]
        for p in parts[1:]:
            result = Node("bin", 4, [result, self.fit(p, 4) if p.n != 4 else p], op="+")
        return body, result


def _helper_text(gen):
    """float3 helper(float3 p, float3 q): its body reads p, q, the uniforms and literals."""
    return "float3 helper(float3 p, float3 q)\n{\n    return p * 0.5f + q + (%s);\n}\n" % hlsl(gen.helper)


def source(gen, body, result):
    """The program's HLSL text."""
    is_vs = gen.profile.startswith("vs")
    lines = ["float4 u0, u1;", "bool gFlag;", "int gCount;"]
    lines += ["float4x%d %s;" % (m.shape[1], name) if m.shape[1] > 1 else "float4x1 %s;" % name
              for name, m in gen.matrices]
    lines.append(_helper_text(gen))
    if is_vs:
        lines.append("float4 main(float4 a : TEXCOORD0, float4 b : TEXCOORD1, float4 c : TEXCOORD2, "
                     "out float4 result : TEXCOORD3) : POSITION\n{")
    else:
        lines.append("float4 main(float4 a : TEXCOORD0, float4 b : TEXCOORD1, float4 c : TEXCOORD2) : COLOR\n{")

    def emit(stmts, indent):
        pad = "    " * indent
        for s in stmts:
            if s[0] == "decl":
                lines.append("%s%s %s = %s;" % (pad, tname(s[2]), s[1], hlsl(s[3])))
            elif s[0] == "assign":
                _, name, mask, op, e = s
                lines.append("%s%s.%s %s %s;" % (pad, name, "".join(COMP[i] for i in mask), op, hlsl(e)))
            elif s[0] == "if":
                lines.append("%sif %s\n%s{" % (pad, hlsl(s[1]), pad))
                emit(s[2], indent + 1)
                lines.append("%s}" % pad)
                if s[3]:
                    lines.append("%selse\n%s{" % (pad, pad))
                    emit(s[3], indent + 1)
                    lines.append("%s}" % pad)
            elif s[0] == "for":
                _, var, trips, target, e = s
                lines.append("%sfor (int %s_ = 0; %s_ < %d; ++%s_)\n%s{" % (pad, var, var, trips, var, pad))
                lines.append("%s    float %s = %s_;" % (pad, var, var))
                lines.append("%s    %s += %s;" % (pad, target, hlsl(e)))
                lines.append("%s}" % pad)
            elif s[0] == "static_if":
                lines.append("%sif (gFlag)\n%s{" % (pad, pad))
                emit(s[1], indent + 1)
                lines.append("%s}" % pad)
            elif s[0] == "static_for":
                _, var, target, e = s
                lines.append("%sfor (int %s = 0; %s < gCount; ++%s)\n%s    %s = %s * 0.5f + %s;"
                             % (pad, var, var, var, pad, target, target, hlsl(e)))
    emit(body, 1)
    if is_vs:
        lines.append("    result = %s;\n    return a;\n}" % hlsl(result))
    else:
        lines.append("    return %s;\n}" % hlsl(result))
    return "\n".join(lines)


# ================================================================ evaluation of a program
def run_reference(gen, body, result, inputs, uniforms):
    """The program's result (L, 4) with error bound and decided lanes, in numpy float64."""
    env = {name: Val(inputs[name], 0.0, np.ones(LANES, bool)) for name in ("a", "b", "c")}
    env["u0"] = Val(np.tile(uniforms["u0"], (LANES, 1)), 0.0, np.ones(LANES, bool))
    env["u1"] = Val(np.tile(uniforms["u1"], (LANES, 1)), 0.0, np.ones(LANES, bool))
    flag, count = uniforms["gFlag"], uniforms["gCount"]

    def helper_value(p, q):
        h = evaluate(gen.helper, {"p": p, "q": q, "u0": env["u0"], "u1": env["u1"]})
        v = p.v * 0.5 + q.v + h.v
        return Val(v, 0.5 * p.e + q.e + h.e + rounding(v) * 3, ok_all(p, q, h))

    env["__helper__"] = helper_value

    def ev(e, scope):
        return evaluate(e, scope)

    def assign(scope, name, mask, op, val):
        cur = scope[name]
        v, err = cur.v.copy(), cur.e.copy()
        val = widen(val, len(mask))
        for j, c in enumerate(mask):
            if op == "=":
                v[:, c], err[:, c] = val.v[:, j], val.e[:, j]
            elif op == "+=":
                v[:, c], err[:, c] = v[:, c] + val.v[:, j], err[:, c] + val.e[:, j]
            elif op == "-=":
                v[:, c], err[:, c] = v[:, c] - val.v[:, j], err[:, c] + val.e[:, j]
            else:
                nv = v[:, c] * val.v[:, j]
                err[:, c] = np.abs(v[:, c]) * val.e[:, j] + np.abs(val.v[:, j]) * err[:, c]
                v[:, c] = nv
            err[:, c] += rounding(v[:, c])
        scope[name] = Val(v, err, ok_all(cur, val))

    def run(stmts, scope):
        for s in stmts:
            if s[0] == "decl":
                scope[s[1]] = widen(ev(s[3], scope), s[2])
            elif s[0] == "assign":
                assign(scope, s[1], s[2], s[3], ev(s[4], scope))
            elif s[0] == "if":
                cond = ev(s[1], scope)
                a = dict(scope)
                run(s[2], a)
                b = dict(scope)
                run(s[3], b)
                take = cond.v[:, 0] != 0
                for name in [n for n in scope if not n.startswith("__")]:
                    x, y = a[name], b[name]
                    scope[name] = Val(np.where(take[:, None], x.v, y.v), np.where(take[:, None], x.e, y.e),
                                      ok_all(x, y, cond))
            elif s[0] == "for":
                _, var, trips, target, e = s
                for i in range(trips):
                    inner = dict(scope)
                    inner[var] = Val(np.full((LANES, 1), float(i)), 0.0, np.ones(LANES, bool))
                    assign(scope, target, list(range(scope[target].n)), "+=", ev(e, inner))
            elif s[0] == "static_if":
                if flag:
                    run(s[1], scope)
            elif s[0] == "static_for":
                _, _var, target, e = s
                for _ in range(count):
                    half = Val(scope[target].v * 0.5, scope[target].e * 0.5, scope[target].ok)
                    val = ev(e, scope)
                    val = widen(val, half.n)
                    v = half.v + val.v
                    scope[target] = Val(v, half.e + val.e + rounding(v) * 2, ok_all(half, val))
        return scope

    scope = run(body, dict(env))
    return ev(result, scope)


# ================================================================ one seed
class Case:
    def __init__(self, seed, profile):
        self.seed, self.profile = seed, profile
        gen = Gen(seed, profile)
        self.gen = gen
        self.body, self.result = gen.program()
        self.text = source(gen, self.body, self.result)
        rng = np.random.default_rng(seed + 7919)
        self.inputs = {n: f32(rng.uniform(-2, 2, (LANES, 4)).round(3)) for n in ("a", "b", "c")}
        self.uniforms = {"u0": f32(rng.uniform(-2, 2, 4).round(3)), "u1": f32(rng.uniform(-2, 2, 4).round(3)),
                         "gFlag": bool(rng.integers(2)), "gCount": int(rng.integers(0, 4))}
        for name, m in gen.matrices:
            self.uniforms[name] = f32(m)

    def reference(self):
        return run_reference(self.gen, self.body, self.result, self.inputs, self.uniforms)

    def compiled(self):
        from runner import Program
        return Program(self.text, self.profile)

    def run_ref(self, prog=None, vm=False):
        """The program's result on REF's executor, or (vm=True) on the C shader VM."""
        prog = prog or self.compiled()
        out = prog.run({"TEXCOORD0": self.inputs["a"], "TEXCOORD1": self.inputs["b"],
                        "TEXCOORD2": self.inputs["c"]}, self.uniforms, n=LANES, vm=vm)
        return out["TEXCOORD3" if self.profile.startswith("vs") else "COLOR0"]

    def check(self, got, want=None):
        """None if got agrees with the reference on every decided lane, else a message."""
        want = want or self.reference()
        allowed = 4 * want.e + 1e-5 * (1 + np.abs(want.v))
        bad = want.ok & ~(np.abs(got - want.v) <= allowed).all(1)
        if bad.any():
            k = int(np.nonzero(bad)[0][0])
            return "lane %d: got %s, want %s (+- %s)" % (k, got[k], want.v[k], allowed[k])
        return None


def over_budget(err):
    """A D3DError for a program the profile cannot hold (ps_2_0's 64 slots, the constant
    registers): the generator's rough budget missed; not a compiler bug."""
    text = str(err)
    return any(code in text for code in ("X5608", "X5609", "D9E041"))


def over_temps(err):
    """More temporaries than the profile has (D9E040). Counted apart from the profile's
    other limits: it depends on this compiler's register allocation (scalars share
    registers since it was seen here, in 0.5 % of the programs)."""
    return "D9E040" in str(err)


def run_seed(seed, profile):
    """(status, message): "ok", "budget" (the program does not fit the profile), "temps" (it
    needs more temporaries than this compiler finds, see over_temps) or "fail"."""
    from d3d9emu import D3DError
    case = Case(seed, profile)
    try:
        prog = case.compiled()
    except D3DError as err:
        if over_budget(err):
            return "budget", str(err).splitlines()[0]
        if over_temps(err):
            return "temps", str(err).splitlines()[0]
        return "fail", "compile error:\n%s\n%s" % (err, case.text)
    except Exception:                       # the compiler must never raise anything else
        import traceback
        return "fail", "internal error:\n%s\n%s" % (traceback.format_exc(), case.text)
    want = case.reference()
    for engine in ENGINES:
        msg = case.check(case.run_ref(prog, vm=engine == "vm"), want)
        if msg:
            return "fail", "%s: %s\n%s" % (engine, msg, case.text)
    if want.ok.mean() < 0.5:
        return "ok", "few decided lanes (%d)" % want.ok.sum()
    return "ok", ""


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", default="0:500", help="START:STOP (default %(default)s)")
    p.add_argument("--seed", type=int, help="one seed")
    p.add_argument("--profiles", nargs="*", default=PROFILES)
    p.add_argument("--show", action="store_true", help="print the program (with --seed)")
    a = p.parse_args(argv)
    seeds = [a.seed] if a.seed is not None else range(*(int(x) for x in a.seeds.split(":")))
    t0 = time.perf_counter()
    counts = {"ok": 0, "budget": 0, "temps": 0, "fail": 0}
    for profile in a.profiles:
        for seed in seeds:
            if a.show:
                print(Case(seed, profile).text)
            status, msg = run_seed(seed, profile)
            counts[status] += 1
            if status == "fail":
                print("FAIL seed %d %s: %s" % (seed, profile, msg), flush=True)
    print("%d ok, %d over the profile's budget, %d over this compiler's temporaries, %d failed in %.1f s" % (
        counts["ok"], counts["budget"], counts["temps"], counts["fail"], time.perf_counter() - t0))
    return 1 if counts["fail"] else 0


if __name__ == "__main__":
    sys.exit(main())
