"""The C-style preprocessor in front of the HLSL compiler and the shader assembler.

``preprocess(source, filename, pDefines, pInclude)`` returns a `PreprocessResult`: the tokens
after macro expansion, each carrying the (file, line, column) of the text it came from (tokens
made by a macro carry the place the macro was used, as fxc reports), the diagnostics, and a
`text()` rendering with a line map for consumers that want text (the assembler).

Supported: comments, ``#define`` (object-like and function-like, ``#`` and ``##``), ``#undef``,
``#include "x"`` / ``<x>`` through an ID3DXInclude-like handler, ``#if``/``#ifdef``/``#ifndef``/
``#elif``/``#else``/``#endif`` with ``defined`` and integer expressions, ``#line``, ``#error``,
``#pragma`` (``pack_matrix`` and ``warning(disable: N)`` are kept for the compiler, every other
pragma warns and is ignored), ``__LINE__``/``__FILE__``, and the ``pDefines`` macros.
"""
import os
import re

from .._ffi import lib
from .diag import Diagnostics, Loc

__all__ = ["D3DXMACRO", "preprocess", "PreprocessResult", "PPToken", "FolderInclude"]


class D3DXMACRO:
    """One ``pDefines`` entry: ``D3DXMACRO("MaxLights", "2")``. A list of them may end with a
    NULL entry (``D3DXMACRO(None, None)`` or ``None``), as in C."""

    __slots__ = ("Name", "Definition")

    def __init__(self, Name=None, Definition=None):
        self.Name = Name
        self.Definition = Definition

    def __repr__(self):
        return "D3DXMACRO(%r, %r)" % (self.Name, self.Definition)


class PPToken:
    """A preprocessing token. kind: 'id', 'num', 'str', 'char', 'punct'."""

    __slots__ = ("kind", "text", "loc", "space", "hide")

    def __init__(self, kind, text, loc, space=False, hide=frozenset()):
        self.kind = kind
        self.text = text
        self.loc = loc
        self.space = space      # whitespace before it in the source
        self.hide = hide        # macros that must not expand it again

    def copy(self, loc=None, hide=None, space=None):
        return PPToken(self.kind, self.text, self.loc if loc is None else loc,
                       self.space if space is None else space, self.hide if hide is None else hide)

    def __repr__(self):
        return "PPToken(%s %r @%s)" % (self.kind, self.text, self.loc)


_PUNCT = sorted("""<<= >>= ... ## ++ -- += -= *= /= %= &= |= ^= && || == != <= >= << >> -> ::
                   + - * / % & | ^ ~ ! = < > ( ) [ ] { } , ; : ? . #""".split(), key=len, reverse=True)
_TOKEN_RE = re.compile(r"""
    (?P<ws>[ \t\r\f\v]+)
  | (?P<num>\.?[0-9](?:[eEpP][+-]|[0-9A-Za-z_.#])*)
  | (?P<id>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<str>"(?:[^"\\\n]|\\.)*")
  | (?P<char>'(?:[^'\\\n]|\\.)*')
  | (?P<punct>%s)
  | (?P<bad>.)
""" % "|".join(re.escape(p) for p in _PUNCT), re.VERBOSE)


def _strip_comments(text):
    """Comments become spaces (newlines inside block comments kept), so columns stay exact."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == '"' or c == "'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(text[i:j + 1])
            i = j + 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        else:
            j = i
            while j < n and text[j] not in "\"'/":
                j += 1
            if j == i:
                j += 1
            out.append(text[i:j])
            i = j
    return "".join(out)


def _logical_lines(text):
    """(first physical line number, [(start offset, physical line)], text) per logical line;
    a backslash at the end of a line splices the next one."""
    phys = text.split("\n")
    lines = []
    i = 0
    while i < len(phys):
        first = i + 1
        segs = []
        buf = ""
        while True:
            line = phys[i]
            segs.append((len(buf), i + 1))
            if line.endswith("\\") and i + 1 < len(phys):
                buf += line[:-1]
                i += 1
                continue
            buf += line
            i += 1
            break
        lines.append((first, segs, buf))
    return lines


class _Macro:
    __slots__ = ("name", "params", "variadic", "body", "loc")

    def __init__(self, name, params, body, loc, variadic=False):
        self.name = name
        self.params = params    # None for object-like
        self.body = body
        self.loc = loc
        self.variadic = variadic

    def same_as(self, other):
        return (self.params == other.params and
                [t.text for t in self.body] == [t.text for t in other.body])


class FolderInclude:
    """The default include handler of the FromFile calls: ``#include "x"`` is read relative to
    the including file's folder, then `folder` (the top file's folder)."""

    def __init__(self, folder):
        self.folder = folder or "."
        self._dirs = {}

    def Open(self, IncludeType, pFileName, pParentData):
        candidates = []
        parent_dir = self._dirs.get(id(pParentData))
        if parent_dir:
            candidates.append(parent_dir)
        candidates.append(self.folder)
        for d in candidates:
            path = os.path.join(d, pFileName)
            if os.path.isfile(path):
                with open(path, "rb") as f:
                    data = f.read()
                self._dirs[id(data)] = os.path.dirname(path)
                return data
        return None

    def Close(self, pData):
        self._dirs.pop(id(pData), None)
        return 0


class PreprocessResult:
    def __init__(self, tokens, diagnostics, pragmas):
        self.tokens = tokens
        self.diagnostics = diagnostics
        self.pragmas = pragmas      # {"pack_matrix": "row_major", ...}

    def text(self):
        """(text, line_map): the tokens as text, one output line per source line they came
        from; line_map[k] is the (file, line) of output line k + 1."""
        out, line_map = [], []
        cur = None
        line = []
        for t in self.tokens:
            key = (t.loc.file, t.loc.line)
            if key != cur:
                if cur is not None:
                    out.append("".join(line))
                    line_map.append(cur)
                cur, line = key, []
            elif t.space:
                line.append(" ")
            line.append(t.text)
        if cur is not None:
            out.append("".join(line))
            line_map.append(cur)
        return "\n".join(out) + ("\n" if out else ""), line_map


def _to_text(data):
    if data is None:
        return None
    if isinstance(data, (bytes, bytearray, memoryview)):
        data = bytes(data)
        return data.split(b"\0", 1)[0].decode("utf-8", errors="replace")
    if hasattr(data, "GetBufferPointer"):
        return _to_text(data.GetBufferPointer())
    return str(data)


class _Preprocessor:
    MAX_INCLUDE_DEPTH = 32

    def __init__(self, include, diags):
        self.include = include
        self.diags = diags
        self.macros = {}
        self.out = []
        self.pragmas = {}

    # ---- tokens ----------------------------------------------------------------------------
    def tokenize(self, text, file, segs, line_base):
        """Tokens of one logical line; segs maps logical offsets to physical lines."""
        toks = []
        space = True
        for m in _TOKEN_RE.finditer(text):
            kind = m.lastgroup
            if kind == "ws":
                space = True
                continue
            start = m.start()
            seg_start, phys = segs[0]
            for s, p in segs:
                if s <= start:
                    seg_start, phys = s, p
            col = start - seg_start + 1
            loc = Loc(file, phys + line_base, col, col + len(m.group()) - 1)
            if kind == "bad":
                kind = "punct"
            toks.append(PPToken(kind, m.group(), loc, space))
            space = False
        return toks

    # ---- macro expansion -----------------------------------------------------------------
    def expand(self, tokens):
        """Macro-expand a token list (Prosser's hide-set algorithm)."""
        stack = list(reversed(tokens))
        out = []
        while stack:
            t = stack.pop()
            if t.kind != "id" or t.text in t.hide:
                out.append(t)
                continue
            if t.text == "__LINE__":
                out.append(PPToken("num", str(t.loc.line), t.loc, t.space))
                continue
            if t.text == "__FILE__":
                out.append(PPToken("str", '"%s"' % t.loc.file, t.loc, t.space))
                continue
            m = self.macros.get(t.text)
            if m is None:
                out.append(t)
                continue
            if m.params is None:
                repl = self.substitute(m, None, t.hide | {m.name}, t)
                stack.extend(reversed(repl))
                continue
            if not stack or stack[-1].text != "(":
                out.append(t)          # a function-like macro name without arguments
                continue
            args, close = self.collect_args(stack, t, m)
            if args is None:
                out.append(t)
                continue
            repl = self.substitute(m, args, (t.hide & close.hide) | {m.name}, t)
            stack.extend(reversed(repl))
        return out

    def collect_args(self, stack, name_tok, m):
        stack.pop()   # '('
        args, cur, depth = [], [], 0
        while stack:
            t = stack.pop()
            if t.text == "(":
                depth += 1
            elif t.text == ")":
                if depth == 0:
                    args.append(cur)
                    if len(args) == 1 and not args[0] and not m.params:
                        args = []
                    want = len(m.params)
                    if m.variadic:
                        if len(args) < want - 1:
                            break
                        if len(args) > want:
                            extra = []
                            for a in args[want - 1:]:
                                if extra:
                                    extra.append(PPToken("punct", ",", a[0].loc if a else t.loc))
                                extra.extend(a)
                            args = args[:want - 1] + [extra]
                    elif len(args) != want:
                        self.diags.error(name_tok.loc, "X1000",
                                         "macro '%s' takes %d argument%s, %d given" %
                                         (m.name, want, "" if want == 1 else "s", len(args)))
                        return None, None
                    return args, t
                depth -= 1
            elif t.text == "," and depth == 0:
                args.append(cur)
                cur = []
                continue
            cur.append(t)
        self.diags.error(name_tok.loc, "X1000", "unterminated argument list invoking macro '%s'" % m.name)
        return None, None

    def substitute(self, m, args, hide, origin):
        body = m.body
        params = m.params or []
        result = []
        i = 0
        while i < len(body):
            t = body[i]
            if args is not None and t.text == "#" and i + 1 < len(body) and body[i + 1].text in params:
                arg = args[params.index(body[i + 1].text)]
                s = "".join((" " if (k and a.space) else "") + a.text for k, a in enumerate(arg))
                s = s.replace("\\", "\\\\").replace('"', '\\"')
                result.append(PPToken("str", '"%s"' % s, origin.loc))
                i += 2
                continue
            pasting = (i + 1 < len(body) and body[i + 1].text == "##") or (i > 0 and body[i - 1].text == "##")
            if t.text == "##" and 0 < i < len(body) - 1:
                # paste the previous result token with the next operand
                i += 1
                nxt = body[i]
                if args is not None and nxt.text in params:
                    right = [a.copy() for a in args[params.index(nxt.text)]]
                else:
                    right = [nxt.copy()]
                if result and right:
                    left = result.pop()
                    text = left.text + right[0].text
                    toks = self.tokenize(text, origin.loc.file, [(0, origin.loc.line)], 0)
                    if len(toks) != 1:
                        self.diags.error(origin.loc, "X1000", "pasting '%s' and '%s' does not give a valid "
                                         "preprocessing token" % (left.text, right[0].text))
                        toks = [left, right[0]]
                    result.extend(toks)
                    result.extend(right[1:])
                else:
                    result.extend(right)
                i += 1
                continue
            if args is not None and t.kind == "id" and t.text in params:
                arg = args[params.index(t.text)]
                if pasting:
                    result.extend(a.copy() for a in arg)
                else:
                    result.extend(self.expand([a.copy() for a in arg]))
            else:
                result.append(t.copy())
            i += 1
        out = []
        for k, t in enumerate(result):
            out.append(PPToken(t.kind, t.text, origin.loc, origin.space if k == 0 else t.space,
                               t.hide | hide))
        return out

    # ---- directives ------------------------------------------------------------------------
    def define(self, toks, loc):
        if not toks or toks[0].kind != "id":
            self.diags.error(loc, "X1000", "#define needs a macro name")
            return
        name = toks[0].text
        params = None
        variadic = False
        rest = toks[1:]
        if rest and rest[0].text == "(" and not rest[0].space:
            params = []
            j = 1
            ok = False
            while j < len(rest):
                t = rest[j]
                if t.text == ")":
                    ok = True
                    j += 1
                    break
                if t.kind == "id":
                    params.append(t.text)
                elif t.text == "...":
                    params.append("__VA_ARGS__")
                    variadic = True
                elif t.text != ",":
                    break
                j += 1
            if not ok:
                self.diags.error(toks[0].loc, "X1000", "bad parameter list in the definition of macro '%s'" % name)
                return
            rest = rest[j:]
        body = [t.copy(space=t.space) for t in rest]
        if body:
            body[0] = body[0].copy(space=False)
        m = _Macro(name, params, body, toks[0].loc, variadic)
        old = self.macros.get(name)
        if old is not None and not old.same_as(m):
            self.diags.warning(toks[0].loc, "X1519", "'%s': macro redefinition" % name)
        self.macros[name] = m

    def eval_if(self, toks, loc):
        # defined X / defined(X) first, then expand, then identifiers are 0
        pre = []
        i = 0
        while i < len(toks):
            t = toks[i]
            if t.text == "defined":
                if i + 1 < len(toks) and toks[i + 1].kind == "id":
                    pre.append(PPToken("num", "1" if toks[i + 1].text in self.macros else "0", t.loc))
                    i += 2
                    continue
                if (i + 3 < len(toks) and toks[i + 1].text == "(" and toks[i + 2].kind == "id"
                        and toks[i + 3].text == ")"):
                    pre.append(PPToken("num", "1" if toks[i + 2].text in self.macros else "0", t.loc))
                    i += 4
                    continue
                self.diags.error(t.loc, "X1000", "'defined' needs a macro name")
                return False
            pre.append(t)
            i += 1
        exp = self.expand(pre)
        try:
            value = _IfParser(exp, loc).parse()
        except _IfError as e:
            self.diags.error(e.loc or loc, "X1000", "invalid #if expression: %s" % e.msg)
            return False
        return value != 0

    def run_file(self, text, file, parent_data, depth):
        text = text.replace("\r\n", "\n").replace("\r", "\n")
        text = _strip_comments(text)
        # conditional stack entries: [active, taken, in_else, loc]
        conds = []
        pending = []
        line_base = 0
        for first, segs, line in _logical_lines(text):
            stripped = line.lstrip()
            active = all(c[0] for c in conds)
            if stripped.startswith("#"):
                if pending:
                    self.out.extend(self.expand(pending))
                    pending = []
                toks = self.tokenize(line, file, segs, line_base)
                hash_tok = toks[0]
                if len(toks) == 1:
                    continue      # the null directive
                d = toks[1]
                name = d.text
                args = toks[2:]
                if name in ("if", "ifdef", "ifndef"):
                    if not active:
                        conds.append([False, True, False, d.loc])
                        continue
                    if name == "if":
                        v = self.eval_if(args, d.loc)
                    else:
                        if not args or args[0].kind != "id":
                            self.diags.error(d.loc, "X1000", "#%s needs a macro name" % name)
                            v = False
                        else:
                            v = (args[0].text in self.macros) == (name == "ifdef")
                    conds.append([v, v, False, d.loc])
                    continue
                if name in ("elif", "else"):
                    if not conds:
                        self.diags.error(d.loc, "X1000", "#%s without #if" % name)
                        continue
                    c = conds[-1]
                    if c[2]:
                        self.diags.error(d.loc, "X1000", "#%s after #else" % name)
                        continue
                    outer = all(x[0] for x in conds[:-1])
                    if c[1] or not outer:
                        c[0] = False
                    elif name == "else":
                        c[0] = c[1] = True
                    else:
                        v = self.eval_if(args, d.loc)
                        c[0] = c[1] = v
                    if name == "else":
                        c[2] = True
                    continue
                if name == "endif":
                    if not conds:
                        self.diags.error(d.loc, "X1000", "#endif without #if")
                    else:
                        conds.pop()
                    continue
                if not active:
                    continue
                if name == "define":
                    self.define(args, d.loc)
                elif name == "undef":
                    if args and args[0].kind == "id":
                        self.macros.pop(args[0].text, None)
                    else:
                        self.diags.error(d.loc, "X1000", "#undef needs a macro name")
                elif name == "include":
                    self.do_include(args, d.loc, text, parent_data, depth)
                elif name == "line":
                    a = self.expand(args)
                    if a and a[0].kind == "num" and a[0].text.isdigit():
                        # the next line is number N
                        line_base = int(a[0].text) - (segs[-1][1] + 1)
                        if len(a) > 1 and a[1].kind == "str":
                            file = a[1].text[1:-1]
                    else:
                        self.diags.error(d.loc, "X1000", "#line needs a line number")
                elif name == "error":
                    msg = line.split("error", 1)[1].strip() if "error" in line else ""
                    self.diags.error(hash_tok.loc, "X1000", "#error: %s" % msg)
                elif name == "pragma":
                    self.pragma(args, d.loc)
                else:
                    self.diags.error(d.loc, "X1000", "unknown preprocessor directive '#%s'" % name)
                continue
            if not active:
                continue
            pending.extend(self.tokenize(line, file, segs, line_base))
        if pending:
            self.out.extend(self.expand(pending))
        for c in conds:
            self.diags.error(c[3], "X1000", "unterminated conditional directive (#if without #endif)")

    def pragma(self, args, loc):
        words = [t.text for t in args]
        if words[:1] == ["pack_matrix"] and len(words) >= 4 and words[2] in ("row_major", "column_major"):
            self.pragmas["pack_matrix"] = words[2]
            return
        if words[:1] == ["warning"] and "disable" in words:
            nums = {w for w in words if w.isdigit()}
            self.pragmas.setdefault("disable", set()).update(nums)
            self.diags.disabled_warnings.update(nums)
            return
        self.diags.warning(loc, "X3568", "'%s' : unknown pragma ignored" % (words[0] if words else ""))

    def do_include(self, args, loc, text, parent_data, depth):
        a = args
        if a and a[0].kind != "str" and a[0].text != "<":
            a = self.expand(args)
        if a and a[0].kind == "str":
            name, kind = a[0].text[1:-1], lib.D3DXINC_LOCAL
        elif a and a[0].text == "<" and any(t.text == ">" for t in a):
            end = [t.text for t in a].index(">")
            name, kind = "".join(t.text for t in a[1:end]), lib.D3DXINC_SYSTEM
        else:
            self.diags.error(loc, "X1000", "#include expects \"FILENAME\" or <FILENAME>")
            return
        where = a[0].loc.span(a[-1].loc)   # fxc marks the file name: (2,10-14) for "n.h"
        if depth >= self.MAX_INCLUDE_DEPTH:
            self.diags.error(where, "X1000", "#include nested too deeply (more than %d levels)" %
                             self.MAX_INCLUDE_DEPTH)
            return
        if self.include is None:
            self.diags.error(where, "X1507", "failed to open source file: '%s'" % name)
            return
        try:
            data = self.include.Open(kind, name, parent_data)
        except Exception:   # a handler that raises is a failed Open (E_FAIL in C)
            data = None
        if isinstance(data, tuple):   # (data, bytes) as the C out-parameters
            data = data[0]
        body = _to_text(data)
        if body is None:
            self.diags.error(where, "X1507", "failed to open source file: '%s'" % name)
            return
        try:
            self.run_file(body, name, data, depth + 1)
        finally:
            close = getattr(self.include, "Close", None)
            if close is not None:
                close(data)


class _IfError(Exception):
    def __init__(self, msg, loc=None):
        self.msg = msg
        self.loc = loc


_INT_RE = re.compile(r"^(0[xX][0-9a-fA-F]+|[0-9]+)[uUlL]*$")


class _IfParser:
    """Integer expressions of #if: C precedence, 64-bit values, identifiers are 0."""

    BIN = [("||",), ("&&",), ("|",), ("^",), ("&",), ("==", "!="), ("<", ">", "<=", ">="),
           ("<<", ">>"), ("+", "-"), ("*", "/", "%")]

    def __init__(self, toks, loc):
        self.toks = toks
        self.i = 0
        self.loc = loc

    def peek(self):
        return self.toks[self.i].text if self.i < len(self.toks) else None

    def take(self):
        t = self.toks[self.i]
        self.i += 1
        return t

    def parse(self):
        if not self.toks:
            raise _IfError("no expression")
        v = self.cond()
        if self.i != len(self.toks):
            raise _IfError("unexpected '%s'" % self.peek(), self.toks[self.i].loc)
        return v

    def cond(self):
        c = self.binary(0)
        if self.peek() == "?":
            self.take()
            a = self.cond()
            if self.peek() != ":":
                raise _IfError("expected ':'")
            self.take()
            b = self.cond()
            return a if c else b
        return c

    def binary(self, level):
        if level == len(self.BIN):
            return self.unary()
        v = self.binary(level + 1)
        while self.peek() in self.BIN[level]:
            op = self.take()
            w = self.binary(level + 1)
            o = op.text
            if o in ("/", "%") and w == 0:
                raise _IfError("division by zero", op.loc)
            if o == "||":
                v = int(bool(v) or bool(w))
            elif o == "&&":
                v = int(bool(v) and bool(w))
            elif o == "/":
                v = int(v / w)
            elif o == "%":
                v = v - int(v / w) * w
            else:
                v = {"|": v | w, "^": v ^ w, "&": v & w, "==": int(v == w), "!=": int(v != w),
                     "<": int(v < w), ">": int(v > w), "<=": int(v <= w), ">=": int(v >= w),
                     "<<": v << (w & 63), ">>": v >> (w & 63), "+": v + w, "-": v - w, "*": v * w}[o]
        return v

    def unary(self):
        p = self.peek()
        if p is None:
            raise _IfError("unexpected end of expression")
        if p in ("!", "-", "+", "~"):
            self.take()
            v = self.unary()
            return {"!": int(not v), "-": -v, "+": v, "~": ~v}[p]
        if p == "(":
            self.take()
            v = self.cond()
            if self.peek() != ")":
                raise _IfError("expected ')'")
            self.take()
            return v
        t = self.take()
        if t.kind == "id":
            return 0
        if t.kind == "num":
            m = _INT_RE.match(t.text)
            if not m:
                raise _IfError("'%s' is not an integer" % t.text, t.loc)
            s = m.group(1)
            if s.lower().startswith("0x"):
                return int(s, 16)
            if len(s) > 1 and s.startswith("0"):
                return int(s, 8)
            return int(s)
        if t.kind == "char":
            body = t.text[1:-1]
            return ord(body[-1]) if body else 0
        raise _IfError("unexpected '%s'" % t.text, t.loc)


def _define_list(pDefines):
    if pDefines is None:
        return []
    if isinstance(pDefines, (D3DXMACRO, tuple)):
        pDefines = [pDefines]
    if type(pDefines) is int and pDefines == 0:
        return []                      # NULL spelled 0
    if not isinstance(pDefines, (list, tuple)):
        raise TypeError("pDefines must be NULL or a list of D3DXMACRO, not %s" % type(pDefines).__name__)
    out = []
    for d in pDefines:
        if d is None:
            break
        if isinstance(d, tuple):
            name, definition = (d + (None,))[:2]
        elif isinstance(d, D3DXMACRO):
            name, definition = d.Name, d.Definition
        else:
            raise TypeError("pDefines must be a list of D3DXMACRO (or (name, definition) tuples), not %s"
                            % type(d).__name__)
        if name is None:
            break
        out.append((str(name), "" if definition is None else str(definition)))
    return out


def preprocess(source, filename="memory", pDefines=None, pInclude=None, diagnostics=None):
    """Preprocess HLSL/assembly source (str or bytes). Diagnostics go into `diagnostics` (a
    `Diagnostics`, new when None); the result's tokens are what the lexer reads."""
    diags = diagnostics if diagnostics is not None else Diagnostics()
    pp = _Preprocessor(pInclude, diags)
    for name, definition in _define_list(pDefines):
        toks = pp.tokenize(name + " " + definition, "<command line>", [(0, 1)], 0)
        pp.define(toks, Loc("<command line>", 1, 1))
    text = _to_text(source)
    pp.run_file(text, filename, source, 0)
    return PreprocessResult(pp.out, diags, pp.pragmas)
