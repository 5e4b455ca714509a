"""Recursive-descent parser for HLSL and the effect (.fx) syntax.

It knows the declared type names (structs, typedefs) while it parses, so `(OutputVS)0` is a
cast and `(x)` a parenthesised expression; `<` opens an annotation or a `<param>` reference
only where those can stand. A syntax error is reported fxc's way (X3000) and the parser skips
to the next `;` or `}` to go on, so one pass reports every error it can.
"""
from . import ast as A
from .diag import Loc

_SCALARS = ("float", "half", "double", "int", "uint", "bool", "dword", "min16float", "min10float",
            "min16int", "min12int", "min16uint")
BUILTIN_TYPES = set(_SCALARS) | {"void", "vector", "matrix", "string", "texture", "texture1D",
                                 "texture2D", "texture3D", "textureCUBE", "Texture", "Texture1D",
                                 "Texture2D", "Texture3D", "TextureCube", "sampler", "sampler1D",
                                 "sampler2D", "sampler3D", "samplerCUBE", "sampler_state",
                                 "SamplerState", "pixelshader", "vertexshader", "PixelShader",
                                 "VertexShader"}
for _s in _SCALARS:
    for _n in range(1, 5):
        BUILTIN_TYPES.add("%s%d" % (_s, _n))
        for _m in range(1, 5):
            BUILTIN_TYPES.add("%s%dx%d" % (_s, _n, _m))
BUILTIN_TYPES.discard("sampler_state")
# object type names fxc takes in any case (Wine's effect tests declare `Vertexshader v;`)
OBJECT_TYPES_ANY_CASE = {"vertexshader", "pixelshader", "texture", "texture1d", "texture2d", "texture3d",
                         "texturecube", "sampler", "sampler1d", "sampler2d", "sampler3d", "samplercube"}

STORAGE = {"uniform", "extern", "static", "const", "shared", "volatile", "precise", "groupshared",
           "inline", "nointerpolation", "linear", "centroid", "noperspective", "sample"}
PARAM_QUALIFIERS = {"in", "out", "inout", "uniform", "const"}
MATRIX_ORDER = {"row_major", "column_major"}

ASSIGN_OPS = {"=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=", "|=", "^="}
BINARY_PREC = [("||",), ("&&",), ("|",), ("^",), ("&",), ("==", "!="), ("<", ">", "<=", ">="),
               ("<<", ">>"), ("+", "-"), ("*", "/", "%")]


class _Sync(Exception):
    """A syntax error was reported; resynchronise."""


class Parser:
    def __init__(self, tokens, diags):
        self.toks = tokens
        self.i = 0
        self.diags = diags
        self.type_names = set()     # user structs and typedefs
        self.scopes = [set()]       # variable names, to let a variable shadow a type name
        self.inline_structs = []    # struct definitions inside declarations (struct {...} x;)
        self.anonymous = 0

    # ---- token helpers ---------------------------------------------------------------------
    @property
    def tok(self):
        return self.toks[self.i]

    def peek(self, k=1):
        j = min(self.i + k, len(self.toks) - 1)
        return self.toks[j]

    def next(self):
        t = self.toks[self.i]
        if t.kind != "eof":
            self.i += 1
        return t

    def at(self, text):
        return self.tok.text == text and self.tok.kind in ("punct", "kw")

    def at_word(self, word):
        """A case-insensitive effect word at this position."""
        return self.tok.kind in ("id", "kw") and self.tok.text.lower() == word

    def accept(self, text):
        if self.at(text):
            return self.next()
        return None

    def expect(self, text, what=None):
        if self.at(text):
            return self.next()
        if text == ">" and self.tok.text in (">>", ">=", ">>="):
            self._split_angle()
            return self.next()
        self.syntax_error()

    def _split_angle(self):
        """`>>` closing two angle brackets (`vector<float, 4>>` is not HLSL, but annotations
        `<int a = 1;>>` are): split the token in place."""
        t = self.tok
        first = type(t)("punct", ">", None, Loc(t.loc.file, t.loc.line, t.loc.col), t.space)
        rest = type(t)("punct", t.text[1:], None, Loc(t.loc.file, t.loc.line, t.loc.col + 1), False)
        self.toks[self.i:self.i + 1] = [first, rest]

    def syntax_error(self, tok=None):
        t = tok or self.tok
        self.diags.error(t.loc, "X3000", "syntax error: unexpected %s" % (
            "end of file" if t.kind == "eof" else "token '%s'" % t.text))
        raise _Sync()

    def ident(self):
        t = self.tok
        if t.kind == "id":
            return self.next()
        self.syntax_error()

    def end_loc(self):
        return self.toks[self.i - 1].loc if self.i else self.tok.loc

    def span(self, start):
        return start.span(self.end_loc())

    # ---- names -----------------------------------------------------------------------------
    def is_type_name(self, name):
        if any(name in s for s in self.scopes[1:]):
            return False
        return name in BUILTIN_TYPES or name in self.type_names or name.lower() in OBJECT_TYPES_ANY_CASE

    def at_type(self):
        t = self.tok
        if t.kind == "kw" and t.text in ("struct", "const", "row_major", "column_major"):
            return True
        return t.kind == "id" and self.is_type_name(t.text)

    def declare_var(self, name):
        self.scopes[-1].add(name)

    # ---- program ---------------------------------------------------------------------------
    def parse_program(self):
        start = self.tok.loc
        decls = []
        while self.tok.kind != "eof":
            before = self.i
            try:
                got = self.top_level()
                decls.extend(self.inline_structs)
                self.inline_structs = []
                decls.extend(got)
            except _Sync:
                decls.extend(self.inline_structs)
                self.inline_structs = []
                self.recover(top=True)
            if self.i == before and self.tok.kind != "eof":
                self.next()
        return A.Program(decls, loc=start)

    def recover(self, top=False):
        depth = 0
        while self.tok.kind != "eof":
            t = self.next()
            if t.text == "{":
                depth += 1
            elif t.text == "}":
                if depth <= 1:
                    if top and self.at(";"):
                        self.next()
                    return
                depth -= 1
            elif t.text == ";" and depth == 0:
                return

    def top_level(self):
        if self.accept(";"):
            return []
        if self.at_word("technique") or self.at_word("technique9") or self.at_word("technique10"):
            return [self.technique()]
        if self.at("typedef"):
            return self.typedef()
        if self.at("struct") and self.peek().kind == "id" and self.peek(2).text == "{":
            s = self.struct_def()
            if self.accept(";"):
                return [s]
            return [s] + self.declarators_after_type(A.TypeRef(s.name, loc=s.loc), set(), s.loc)
        start = self.tok.loc
        storage, tref = self.decl_specifiers()
        name_tok = self.ident()
        if self.at("("):
            return [self.function(tref, name_tok, storage, start)]
        return self.declarators_after_type(tref, storage, start, first=name_tok)

    def decl_specifiers(self):
        storage = set()
        order = set()
        while True:
            t = self.tok
            if t.kind == "kw" and t.text in STORAGE:
                storage.add(self.next().text)
            elif t.kind == "kw" and t.text in MATRIX_ORDER:
                order.add(self.next().text)
            else:
                break
        if not self.at_type() and not self.at("struct"):
            if self.tok.kind == "id":
                # an unknown type name: fxc reports it as a syntax error at the name
                self.diags.error(self.tok.loc, "X3000", "unrecognized identifier '%s'" % self.tok.text)
                raise _Sync()
            self.syntax_error()
        tref = self.type_ref()
        while self.tok.kind == "kw" and (self.tok.text in STORAGE or self.tok.text in MATRIX_ORDER):
            t = self.next().text
            (order if t in MATRIX_ORDER else storage).add(t)
        tref.modifiers |= order | ({"const"} & storage)
        return storage, tref

    def type_ref(self):
        start = self.tok.loc
        mods = set()
        while self.tok.kind == "kw" and self.tok.text in (MATRIX_ORDER | {"const"}):
            mods.add(self.next().text)
        if self.accept("struct"):
            if (self.tok.kind == "id" and self.peek().text == "{") or self.at("{"):
                s = self.struct_def(keyword_taken=True)
                self.inline_structs.append(s)
                return A.TypeRef(s.name, modifiers=mods, loc=start)
            name = self.ident().text
            return A.TypeRef(name, modifiers=mods, loc=self.span(start))
        t = self.tok
        if t.kind != "id" or not self.is_type_name(t.text):
            self.syntax_error()
        self.next()
        args = []
        if t.text in ("vector", "matrix") and self.at("<"):
            self.next()
            while True:
                if self.tok.kind == "id" and self.is_type_name(self.tok.text):
                    args.append(self.next().text)
                elif self.tok.kind == "int":
                    args.append(self.next().value)
                else:
                    self.syntax_error()
                if self.at(">") or self.tok.text in (">>", ">="):
                    self.expect(">")
                    break
                self.expect(",")
        elif t.text.lower().startswith(("texture", "sampler")) and self.at("<"):
            # texture2D<float4> style: accepted, the argument is ignored
            self.next()
            while not self.at(">") and self.tok.kind != "eof":
                self.next()
            self.expect(">")
        return A.TypeRef(t.text, args, mods, loc=self.span(start))

    def struct_def(self, keyword_taken=False):
        start = self.tok.loc
        if not keyword_taken:
            self.expect("struct")
        if self.at("{"):
            # an anonymous struct (struct { float e; } f;): a name nobody can write
            self.anonymous += 1
            name_tok = type(self.tok)("id", "<anonymous struct %d>" % self.anonymous, None, self.tok.loc)
        else:
            name_tok = self.ident()
        self.type_names.add(name_tok.text)
        self.expect("{")
        members = []
        while not self.at("}"):
            if self.tok.kind == "eof":
                self.syntax_error()
            try:
                mstart = self.tok.loc
                storage, tref = self.decl_specifiers()
                while True:
                    nt = self.ident()
                    d = A.VarDecl(nt.text, tref, storage=set(storage), loc=mstart, name_loc=nt.loc)
                    d.dims = self.array_dims()
                    self.semantics(d)
                    members.append(d)
                    if not self.accept(","):
                        break
                self.expect(";")
            except _Sync:
                self.recover()
        self.expect("}")
        return A.StructDecl(name_tok.text, members, loc=start.span(name_tok.loc))

    def typedef(self):
        start = self.next().loc
        storage, tref = self.decl_specifiers()
        out = []
        while True:
            nt = self.ident()
            dims = self.array_dims()
            self.type_names.add(nt.text)
            out.append(A.Typedef(nt.text, tref, dims, loc=start.span(nt.loc)))
            if not self.accept(","):
                break
        self.expect(";")
        return out

    def array_dims(self):
        dims = []
        while self.at("["):
            self.next()
            if self.at("]"):
                dims.append(None)
            else:
                dims.append(self.expression())
            self.expect("]")
        return dims

    def semantics(self, d):
        """`: SEMANTIC`, `: register(c0)`, `: packoffset(...)`, then `< annotations >`."""
        while self.at(":"):
            self.next()
            if self.at("register"):
                self.next()
                self.expect("(")
                parts = []
                while not self.at(")") and self.tok.kind != "eof":
                    parts.append(self.next().text)
                self.expect(")")
                d.register = "".join(parts)
            elif self.at("packoffset"):
                self.next()
                self.expect("(")
                while not self.at(")") and self.tok.kind != "eof":
                    self.next()
                self.expect(")")
            else:
                t = self.tok
                if t.kind not in ("id", "kw"):
                    self.syntax_error()
                self.next()
                d.semantic = t.text
        if self.at("<") and hasattr(d, "annotations"):
            d.annotations = self.annotations()

    def annotations(self):
        self.expect("<")
        out = []
        while not (self.at(">") or self.tok.text in (">>", ">=")):
            if self.tok.kind == "eof":
                self.syntax_error()
            start = self.tok.loc
            storage, tref = self.decl_specifiers()
            nt = self.ident()
            d = A.VarDecl(nt.text, tref, storage=storage, loc=start, name_loc=nt.loc)
            d.dims = self.array_dims()
            if self.accept("="):
                d.init = self.initializer()
            self.expect(";")
            out.append(d)
        self.expect(">")
        return out

    def declarators_after_type(self, tref, storage, start, first=None):
        out = []
        name_tok = first
        while True:
            if name_tok is None:
                name_tok = self.ident()
            d = A.VarDecl(name_tok.text, tref, storage=set(storage), loc=start, name_loc=name_tok.loc)
            d.dims = self.array_dims()
            self.semantics(d)
            if self.accept("="):
                d.init = self.initializer()
            d.loc = start.span(name_tok.loc)
            self.declare_var(name_tok.text) if len(self.scopes) > 1 else None
            out.append(d)
            if not self.accept(","):
                break
            name_tok = None
        self.expect(";")
        return out

    def initializer(self):
        if self.at("{"):
            return self.init_list()
        if self.at_word("sampler_state"):
            return self.sampler_state()
        if self.at_word("compile"):
            return self.compile_expr()
        return self.assignment()

    def init_list(self):
        start = self.expect("{").loc
        items = []
        while not self.at("}"):
            items.append(self.init_list() if self.at("{") else self.assignment())
            if not self.accept(","):
                break
        self.expect("}")
        return A.InitList(items, loc=self.span(start))

    def sampler_state(self):
        start = self.next().loc
        self.expect("{")
        states = self.state_list()
        self.expect("}")
        return A.SamplerState(states, loc=start)

    # ---- functions -------------------------------------------------------------------------
    def function(self, rtype, name_tok, storage, start):
        self.expect("(")
        params = []
        self.scopes.append(set())
        try:
            if self.at("void") and self.peek().text == ")":
                self.next()
            while not self.at(")"):
                params.append(self.param())
                if not self.accept(","):
                    break
            self.expect(")")
            f = A.FunctionDecl(name_tok.text, rtype, params, loc=start.span(name_tok.loc),
                               name_loc=name_tok.loc)
            if self.at(":"):
                self.next()
                f.semantic = self.next().text
            if self.accept(";"):
                return f
            f.body = self.block()
            f.end_loc = self.end_loc()
            return f
        finally:
            self.scopes.pop()

    def param(self):
        start = self.tok.loc
        quals = set()
        while self.tok.kind == "kw" and self.tok.text in (PARAM_QUALIFIERS | STORAGE | MATRIX_ORDER):
            t = self.tok.text
            if t in MATRIX_ORDER:
                break
            quals.add(self.next().text)
        tref = self.type_ref()
        while self.tok.kind == "kw" and self.tok.text in PARAM_QUALIFIERS:
            quals.add(self.next().text)
        nt = self.ident()
        p = A.Param(nt.text, tref, qualifiers=quals, loc=start.span(nt.loc), name_loc=nt.loc)
        p.dims = self.array_dims()
        self.semantics(p)
        if self.accept("="):
            p.init = self.assignment()
        self.declare_var(nt.text)
        return p

    # ---- statements ------------------------------------------------------------------------
    def block(self):
        start = self.expect("{").loc
        self.scopes.append(set())
        stmts = []
        try:
            while not self.at("}"):
                if self.tok.kind == "eof":
                    self.syntax_error()
                before = self.i
                try:
                    stmts.append(self.statement())
                except _Sync:
                    self.recover()
                if self.i == before:
                    self.next()
            self.expect("}")
        finally:
            self.scopes.pop()
        return A.Block(stmts, loc=start)

    def attributes(self):
        attrs = []
        while self.at("["):
            self.next()
            name = self.ident().text.lower()
            args = []
            if self.accept("("):
                while not self.at(")"):
                    args.append(self.expression())
                    if not self.accept(","):
                        break
                self.expect(")")
            self.expect("]")
            attrs.append((name, args))
        return attrs

    def statement(self):
        t = self.tok
        start = t.loc
        attrs = self.attributes() if self.at("[") else []
        t = self.tok
        if t.text == "{" and t.kind == "punct":
            return self.block()
        if t.kind == "kw":
            k = t.text
            if k == "if":
                self.next()
                self.expect("(")
                cond = self.expression()
                self.expect(")")
                then = self.statement()
                else_ = None
                if self.accept("else"):
                    else_ = self.statement()
                return A.If(cond, then, else_, attrs, loc=start)
            if k == "for":
                self.next()
                self.expect("(")
                self.scopes.append(set())
                try:
                    if self.at(";"):
                        self.next()
                        init = None
                    elif self.at_type() or (self.tok.kind == "kw" and self.tok.text in STORAGE):
                        init = self.local_decl()
                    else:
                        init = A.ExprStmt(self.expression(), loc=self.tok.loc)
                        self.expect(";")
                    cond = None if self.at(";") else self.expression()
                    self.expect(";")
                    step = None if self.at(")") else self.expression()
                    self.expect(")")
                    body = self.statement()
                finally:
                    self.scopes.pop()
                return A.For(init, cond, step, body, attrs, loc=start)
            if k == "while":
                self.next()
                self.expect("(")
                cond = self.expression()
                self.expect(")")
                return A.While(cond, self.statement(), attrs, loc=start)
            if k == "do":
                self.next()
                body = self.statement()
                self.expect("while")
                self.expect("(")
                cond = self.expression()
                self.expect(")")
                self.expect(";")
                return A.DoWhile(body, cond, attrs, loc=start)
            if k == "break":
                self.next()
                self.expect(";")
                return A.Break(loc=start.span(t.loc))
            if k == "continue":
                self.next()
                self.expect(";")
                return A.Continue(loc=start)
            if k == "return":
                self.next()
                value = None if self.at(";") else self.expression()
                self.expect(";")
                return A.Return(value, loc=start)
            if k == "discard":
                self.next()
                self.expect(";")
                return A.Discard(loc=start)
            if k == "switch":
                self.diags.error(t.loc, "D9E001", "d3d9emu: 'switch' is not supported; use if/else")
                raise _Sync()
            if k in STORAGE or k in ("struct", "const", "row_major", "column_major"):
                return self.local_decl()
        if t.kind == "punct" and t.text == ";":
            self.next()
            return A.Empty(loc=start)
        if t.kind == "id" and self.is_type_name(t.text) and self.peek().kind == "id":
            return self.local_decl()
        if (t.kind == "id" and t.text in ("vector", "matrix") and self.peek().text == "<"
                and self.is_type_name(t.text)):
            save = self.i
            try:
                self.type_ref()
                is_decl = self.tok.kind == "id"
            except _Sync:
                is_decl = False
                self.diags.items.pop()
            self.i = save
            if is_decl:
                return self.local_decl()
        e = self.expression()
        self.expect(";")
        return A.ExprStmt(e, loc=start)

    def local_decl(self):
        start = self.tok.loc
        storage, tref = self.decl_specifiers()
        decls = self.declarators_after_type(tref, storage, start)
        for d in decls:
            self.declare_var(d.name)
        return A.DeclStmt(decls, loc=start)

    # ---- expressions -----------------------------------------------------------------------
    def expression(self):
        e = self.assignment()
        while self.at(","):
            self.next()
            r = self.assignment()
            e = A.Comma(e, r, loc=e.loc.span(r.loc))
        return e

    def assignment(self):
        start = self.tok.loc
        lhs = self.ternary()
        if self.tok.kind == "punct" and self.tok.text in ASSIGN_OPS:
            op = self.next().text
            rhs = self.assignment()
            return A.Assign(op, lhs, rhs, loc=start.span(self.end_loc()))
        return lhs

    def ternary(self):
        start = self.tok.loc
        c = self.binary(0)
        if self.accept("?"):
            a = self.assignment()
            self.expect(":")
            b = self.assignment()
            return A.Ternary(c, a, b, loc=start.span(self.end_loc()))
        return c

    def binary(self, level):
        if level == len(BINARY_PREC):
            return self.unary()
        start = self.tok.loc
        left = self.binary(level + 1)
        while self.tok.kind == "punct" and self.tok.text in BINARY_PREC[level]:
            op = self.next().text
            right = self.binary(level + 1)
            left = A.Binary(op, left, right, loc=start.span(self.end_loc()))
        return left

    def unary(self):
        t = self.tok
        start = t.loc
        if t.kind == "punct" and t.text in ("-", "+", "!", "~", "++", "--"):
            self.next()
            operand = self.unary()
            return A.Unary(t.text, operand, loc=start.span(self.end_loc()))
        if t.kind == "punct" and t.text == "(" and self.is_cast():
            self.next()
            tref = self.type_ref()
            dims = self.array_dims()
            self.expect(")")
            operand = self.unary()
            return A.Cast(tref, dims, operand, loc=start.span(self.end_loc()))
        return self.postfix()

    def is_cast(self):
        nxt = self.peek()
        if nxt.kind == "kw" and nxt.text in ("const", "row_major", "column_major", "struct"):
            return True
        if nxt.kind != "id" or not self.is_type_name(nxt.text):
            return False
        after = self.peek(2)
        return after.text in (")", "<", "[")

    def postfix(self):
        start = self.tok.loc
        e = self.primary()
        while True:
            t = self.tok
            if t.kind != "punct":
                break
            if t.text == ".":
                self.next()
                nt = self.tok
                if nt.kind not in ("id", "kw"):
                    self.syntax_error()
                self.next()
                e = A.Member(e, nt.text, nt.loc, loc=start.span(nt.loc))
            elif t.text == "[":
                self.next()
                idx = self.expression()
                self.expect("]")
                e = A.Index(e, idx, loc=start.span(self.end_loc()))
            elif t.text in ("++", "--"):
                self.next()
                e = A.Postfix(t.text, e, loc=start.span(t.loc))
            else:
                break
        return e

    def primary(self):
        t = self.tok
        if t.kind == "float":
            self.next()
            return A.Literal(t.value, "float", t.text, loc=t.loc)
        if t.kind == "int":
            self.next()
            return A.Literal(t.value, "int", t.text, loc=t.loc)
        if t.kind == "str":
            self.next()
            return A.Literal(t.value, "string", t.text, loc=t.loc)
        if t.kind == "kw" and t.text in ("true", "false"):
            self.next()
            return A.Literal(t.text == "true", "bool", t.text, loc=t.loc)
        if t.kind == "punct" and t.text == "(":
            self.next()
            e = self.expression()
            self.expect(")")
            return e
        if t.kind == "id":
            if self.is_type_name(t.text) and (self.peek().text == "(" or
                                              (t.text in ("vector", "matrix") and self.peek().text == "<")):
                tref = self.type_ref()
                self.expect("(")
                args = self.call_args()
                return A.Constructor(tref, args, loc=t.loc.span(self.end_loc()))
            self.next()
            if self.at("("):
                self.next()
                args = self.call_args()
                return A.Call(t.text, args, t.loc, loc=t.loc.span(self.end_loc()))
            return A.Ident(t.text, loc=t.loc)
        self.syntax_error()

    def call_args(self):
        args = []
        while not self.at(")"):
            args.append(self.assignment())
            if not self.accept(","):
                break
        self.expect(")")
        return args

    # ---- effects ---------------------------------------------------------------------------
    def technique(self):
        kw = self.next()
        name = self.next().text if self.tok.kind == "id" else None
        annotations = self.annotations() if self.at("<") else []
        self.expect("{")
        passes = []
        while not self.at("}"):
            if self.tok.kind == "eof":
                self.syntax_error()
            try:
                passes.append(self.pass_())
            except _Sync:
                self.recover()
        self.expect("}")
        return A.Technique(name, annotations, passes, kw.text.lower(), loc=kw.loc)

    def pass_(self):
        if not self.at_word("pass"):
            self.syntax_error()
        kw = self.next()
        name = self.next().text if self.tok.kind == "id" else None
        annotations = self.annotations() if self.at("<") else []
        self.expect("{")
        states = self.state_list()
        self.expect("}")
        return A.Pass(name, annotations, states, loc=kw.loc)

    def state_list(self):
        states = []
        while not self.at("}"):
            if self.tok.kind == "eof":
                self.syntax_error()
            try:
                start = self.tok.loc
                nt = self.tok
                if nt.kind not in ("id", "kw"):
                    self.syntax_error()
                self.next()
                index = None
                if self.accept("["):
                    index = self.expression()
                    self.expect("]")
                self.expect("=")
                value = self.state_value()
                self.expect(";")
                states.append(A.StateAssign(nt.text, index, value, loc=start.span(nt.loc)))
            except _Sync:
                self.recover()
        return states

    def state_value(self):
        if self.at_word("compile"):
            return self.compile_expr()
        if self.at("<"):
            start = self.next().loc
            nt = self.ident()
            self.expect(">")
            return A.AngleRef(nt.text, loc=start.span(self.end_loc()))
        if self.at("{"):
            return self.init_list()
        if self.at_word("asm"):
            self.diags.error(self.tok.loc, "D9E002", "d3d9emu: asm shader blocks in effects are not supported")
            raise _Sync()
        return self.assignment()

    def compile_expr(self):
        start = self.next().loc
        prof = self.tok
        if prof.kind not in ("id", "kw"):
            self.syntax_error()
        self.next()
        et = self.ident()
        self.expect("(")
        args = self.call_args()
        return A.Compile(prof.text, et.text, args, et.loc, loc=start.span(self.end_loc()))


def parse(tokens, diags):
    return Parser(tokens, diags).parse_program()
