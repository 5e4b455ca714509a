"""Static flow control: which uniform bools and ints go to b# / i# registers, and what a loop
body assigns.

fxc compiles `if (gFlag)` on a uniform bool to `if b#` and `for (int i = 0; i < gCount; ++i)` on
a uniform int to `rep i#` when the profile has static flow control (vs_2_0 and later, ps_2_x,
ps_3_0); the constant table then lists the parameter in the bool or int register set. A
parameter that is also read as a value anywhere in the entry point (reachable functions
included) stays in a float register instead, and its ifs are flattened (its loops cannot be
unrolled: X3511).
"""
from . import ast as A
from . import types as T


def _uniform_scalar(e, base):
    """The symbol when e names a uniform scalar global of the given base type."""
    if not isinstance(e, A.Ident):
        return None
    sym = e.symbol
    if sym is None or sym.kind != "global" or not sym.uniform:
        return None
    t = sym.type
    if isinstance(t, T.Numeric) and t.kind == "scalar" and t.base == base:
        return sym
    return None


def if_condition(cond):
    """(symbol, negated) when an if condition is a uniform bool or its negation, else None."""
    neg = False
    while isinstance(cond, A.Unary) and cond.op == "!":
        neg = not neg
        cond = cond.operand
    sym = _uniform_scalar(cond, "bool")
    return (sym, neg) if sym is not None else None


def counted_loop(s):
    """(loop variable decl, count symbol) for `for (int i = 0; i < n; ++i)` with n a uniform int
    (i++, ++i, i += 1 as the step), else None."""
    if not isinstance(s, A.For) or not isinstance(s.init, A.DeclStmt) or len(s.init.decls) != 1:
        return None
    d = s.init.decls[0]
    if not (isinstance(d.init, A.Literal) and d.init.kind in ("int", "float") and d.init.value == 0):
        return None
    c = s.cond
    if not (isinstance(c, A.Binary) and c.op == "<" and isinstance(c.left, A.Ident) and
            c.left.symbol is not None and c.left.symbol.decl is d):
        return None
    n = _uniform_scalar(c.right, "int")
    if n is None:
        return None
    st = s.step
    ok = (isinstance(st, (A.Postfix, A.Unary)) and st.op == "++" and _is_var(getattr(st, "operand", None), d)) or \
        (isinstance(st, A.Assign) and st.op == "+=" and _is_var(st.target, d) and
         isinstance(st.value, A.Literal) and st.value.value == 1)
    return (d, n) if ok else None


def _is_var(e, decl):
    return isinstance(e, A.Ident) and e.symbol is not None and e.symbol.decl is decl


def _children(node):
    for f in getattr(node, "__dataclass_fields__", {}):
        if f in ("type", "symbol", "target", "function", "resolved_type", "loc", "name_loc", "end_loc"):
            continue
        v = getattr(node, f)
        if isinstance(v, A.Node):
            yield v
        elif isinstance(v, list):
            for x in v:
                if isinstance(x, A.Node):
                    yield x


def reachable_functions(func):
    out, stack = [], [func]
    seen = set()
    while stack:
        f = stack.pop()
        if id(f) in seen or f.body is None:
            continue
        seen.add(id(f))
        out.append(f)
        stack.extend(getattr(f, "callees", ()))
    return out


def classify(func):
    """The uniform symbols that only steer static flow control in the entry point `func`:
    {id(symbol): symbol} of bools used as if conditions and ints used as counted-loop bounds,
    never read as values."""
    flow, value = {}, set()

    def visit(node):
        if isinstance(node, A.If):
            hit = if_condition(node.cond)
            if hit is not None:
                flow[id(hit[0])] = hit[0]
            else:
                visit(node.cond)
            visit(node.then)
            if node.else_ is not None:
                visit(node.else_)
            return
        if isinstance(node, A.For):
            hit = counted_loop(node)
            if hit is not None:
                flow[id(hit[1])] = hit[1]
                visit(node.init)
                visit(node.cond.left)
                visit(node.step)
                visit(node.body)
                return
        if isinstance(node, A.Ident):
            sym = node.symbol
            if sym is not None and sym.kind == "global" and sym.uniform:
                value.add(id(sym))
            return
        for ch in _children(node):
            visit(ch)

    for f in reachable_functions(func):
        visit(f.body)
    return {k: s for k, s in flow.items() if k not in value}


def assigned_decls(body, calls_seen=None):
    """Declarations (VarDecl / Param objects) that statements in `body` may assign, including
    static globals assigned in the functions it calls."""
    out = {}
    calls_seen = set() if calls_seen is None else calls_seen

    def root(e):
        while isinstance(e, (A.Member, A.Index)):
            e = e.obj
        return e

    def note(e):
        r = root(e)
        if isinstance(r, A.Ident) and r.symbol is not None and r.symbol.decl is not None:
            d = r.symbol.decl
            out[id(getattr(d, "p", d))] = getattr(d, "p", d)

    def visit(node):
        if isinstance(node, A.Assign):
            note(node.target)
        elif isinstance(node, (A.Postfix,)) or (isinstance(node, A.Unary) and node.op in ("++", "--")):
            note(node.operand)
        elif isinstance(node, A.Call) and isinstance(node.target, A.FunctionDecl):
            f = node.target
            for p, a in zip(f.params, node.args):
                if "out" in p.qualifiers or "inout" in p.qualifiers:
                    note(a)
            if id(f) not in calls_seen and f.body is not None:
                calls_seen.add(id(f))
                for k, d in assigned_decls(f.body, calls_seen).items():
                    if isinstance(d, A.VarDecl) and "static" in d.storage:
                        out[k] = d
        for ch in _children(node):
            visit(ch)

    visit(body)
    return out


def has_jumps(body):
    """True when the body (not nested functions) contains break, continue, return or discard."""
    if isinstance(body, (A.Break, A.Continue, A.Return, A.Discard)):
        return True
    return any(has_jumps(ch) for ch in _children(body) if not isinstance(ch, A.FunctionDecl))
