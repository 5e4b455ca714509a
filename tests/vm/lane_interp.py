"""A test oracle: the D3D9 shader model interpreted one lane at a time, in plain Python with
numpy float32 scalars, straight from docs/shader-arithmetic.md. One lane at a time, flow control
is ordinary control flow (no masks), so it checks the lowering's masks, loops, breaks, calls
and predication independently of the VM. Only the exactly-rounded instructions are
implemented (no exp, log, pow, sincos, lit): results must match the VM bit for bit."""
import numpy as np

from d3d9emu._ffi import lib as R

F = np.float32
FLT_MAX = np.finfo(np.float32).max
CONST = (R.D3DSPR_CONST, R.D3DSPR_CONST2, R.D3DSPR_CONST3, R.D3DSPR_CONST4)


def flush(x):
    x = F(x)
    return F(np.copysign(0.0, x)) if x != 0 and abs(x) < np.finfo(np.float32).tiny else x


def lmul(a, b):                       # R2
    if a == 0 or b == 0:
        return F(0.0)
    with np.errstate(all="ignore"):
        return flush(F(a) * F(b))


def add(a, b):
    with np.errstate(all="ignore"):
        return flush(F(a) + F(b))


def sub(a, b):
    with np.errstate(all="ignore"):
        return flush(F(a) - F(b))


def dot(a, b, n):
    acc = lmul(a[0], b[0])
    for k in range(1, n):
        acc = add(acc, lmul(a[k], b[k]))
    return acc


def rcp(x):
    with np.errstate(all="ignore"):
        return F(FLT_MAX) if x == 0 else flush(F(1) / x)


def rsq(x):
    a = abs(F(x))
    with np.errstate(all="ignore"):
        return F(FLT_MAX) if a == 0 else flush(F(1) / np.sqrt(a))


def sat(x):
    x = x if x > 0 else F(0)
    return x if x < 1 else F(1)


def floor(x):
    return F(np.floor(x)) if np.isfinite(x) else x


CMP = {R.D3DSPC_GT: lambda a, b: a > b, R.D3DSPC_GE: lambda a, b: a >= b, R.D3DSPC_LT: lambda a, b: a < b,
       R.D3DSPC_LE: lambda a, b: a <= b, R.D3DSPC_EQ: lambda a, b: a == b, R.D3DSPC_NE: lambda a, b: a != b}


class Break(Exception):
    pass


class Lane:
    def __init__(self, program, f, i, b, inputs):
        self.p = program
        self.f = {k: [flush(x) for x in f[k]] for k in range(len(f))}
        for ins in program.defs:
            if ins.opcode == R.D3DSIO_DEF:
                self.f[ins.dst.index] = [flush(F(x)) for x in np.array(ins.raw_values, np.uint32).view(np.float32)]
        self.i = {k: list(i[k]) for k in range(len(i))}
        self.b = {k: int(b[k]) for k in range(len(b))}
        for ins in program.defs:
            if ins.opcode == R.D3DSIO_DEFI:
                self.i[ins.dst.index] = list(ins.values)
            elif ins.opcode == R.D3DSIO_DEFB:
                self.b[ins.dst.index] = int(bool(ins.values[0]))
        self.regs = {}
        self.killed = False
        for (rt, idx, c), v in inputs.items():
            self.reg(rt, idx)[c] = flush(v)
        self.al = []
        self.code = [x for x in program.instructions if not x.is_declaration]
        self.labels = {x.srcs[0].index: n for n, x in enumerate(self.code) if x.opcode == R.D3DSIO_LABEL}
        self.match = self.matching()

    def matching(self):
        """index of the else/endif/endloop matching each block opener (and of each else)."""
        out, stack = {}, []
        for n, ins in enumerate(self.code):
            op = ins.opcode
            if op in (R.D3DSIO_IF, R.D3DSIO_IFC, R.D3DSIO_REP, R.D3DSIO_LOOP):
                stack.append(n)
            elif op == R.D3DSIO_ELSE:
                out[stack[-1]] = n
                stack[-1] = n
            elif op in (R.D3DSIO_ENDIF, R.D3DSIO_ENDREP, R.D3DSIO_ENDLOOP):
                out[stack.pop()] = n
        return out

    def reg(self, rt, idx):
        return self.regs.setdefault((rt, idx), [F(0)] * 4)

    def const(self, idx):
        return self.f.get(idx, [F(0)] * 4)

    def read(self, src, c):
        rt = src.reg_type
        comp = src.swizzle[c]
        if rt in CONST:
            idx = src.index
            if src.rel is not None:
                off = self.al[-1] if src.rel.is_loop else self.reg(R.D3DSPR_ADDR, 0)[src.rel.component]
                idx = idx + int(off)
                x = self.const(idx)[comp] if 0 <= idx < self.nf else F(0)
            else:
                x = self.const(idx)[comp]
        elif rt == R.D3DSPR_CONSTBOOL:
            return self.b.get(src.index, 0)
        elif src.rel is not None:          # ps_3_0 v[aL + n]
            idx = src.index + self.al[-1]
            x = self.reg(rt, idx)[comp] if 0 <= idx < 10 else F(0)
        else:
            x = self.reg(rt, src.index)[comp]
        m = src.modifier
        if m in (R.D3DSPSM_ABS, R.D3DSPSM_ABSNEG):
            x = abs(x)
        if m in (R.D3DSPSM_NEG, R.D3DSPSM_ABSNEG):
            x = -x
        return F(x)

    def write(self, ins, values):
        d = ins.dst
        for c, v in values.items():
            if not d.write_mask >> c & 1:
                continue
            if d.saturate:
                v = sat(v)
            if ins.predicate is not None:
                p = self.reg(R.D3DSPR_PREDICATE, 0)[ins.predicate.swizzle[c]]
                if bool(p) == (ins.predicate.modifier == R.D3DSPSM_NOT):
                    continue
            if d.rel is not None:
                idx = d.index + self.al[-1]
                if 0 <= idx < 12:
                    self.reg(d.reg_type, idx)[c] = v
                continue
            self.reg(d.reg_type, d.index)[c] = v

    def run(self, nf):
        self.nf = nf
        self.block(0, len(self.code))
        return self.regs

    def block(self, start, end):
        n = start
        while n < end:
            ins = self.code[n]
            op = ins.opcode
            if op in (R.D3DSIO_RET, R.D3DSIO_LABEL):
                return
            if op in (R.D3DSIO_IF, R.D3DSIO_IFC):
                if op == R.D3DSIO_IF:
                    cond = self.truth(ins.srcs[0])
                else:
                    cond = CMP[ins.comparison](self.read(ins.srcs[0], 0), self.read(ins.srcs[1], 0))
                mid = self.match[n]
                stop = self.match.get(mid, mid) if self.code[mid].opcode == R.D3DSIO_ELSE else mid
                if cond:
                    self.block(n + 1, mid)
                elif mid != stop:
                    self.block(mid + 1, stop)
                n = stop + 1
                continue
            if op in (R.D3DSIO_REP, R.D3DSIO_LOOP):
                iv = self.i.get((ins.srcs[1] if op == R.D3DSIO_LOOP else ins.srcs[0]).index, [0, 0, 0, 0])
                count = min(max(iv[0], 0), 255)
                stop = self.match[n]
                if op == R.D3DSIO_LOOP:
                    self.al.append(min(max(iv[1], 0), 255))
                    step = min(max(iv[2], -128), 127)
                try:
                    for _ in range(count):
                        self.block(n + 1, stop)
                        if op == R.D3DSIO_LOOP:
                            self.al[-1] += step
                except Break:
                    pass
                if op == R.D3DSIO_LOOP:
                    self.al.pop()
                n = stop + 1
                continue
            if op == R.D3DSIO_BREAK:
                raise Break
            if op == R.D3DSIO_BREAKC:
                if CMP[ins.comparison](self.read(ins.srcs[0], 0), self.read(ins.srcs[1], 0)):
                    raise Break
            elif op == R.D3DSIO_BREAKP:
                if self.truth(ins.srcs[0]):
                    raise Break
            elif op == R.D3DSIO_CALL:
                self.block(self.labels[ins.srcs[0].index] + 1, len(self.code))
            elif op == R.D3DSIO_CALLNZ:
                if self.truth(ins.srcs[1]):
                    self.block(self.labels[ins.srcs[0].index] + 1, len(self.code))
            else:
                self.arith(ins)
            n += 1

    def truth(self, src):
        if src.reg_type == R.D3DSPR_CONSTBOOL:
            t = bool(self.b.get(src.index, 0))
        else:
            t = bool(self.reg(R.D3DSPR_PREDICATE, 0)[src.swizzle[0]])
        return t != (src.modifier == R.D3DSPSM_NOT)

    def arith(self, ins):
        op = ins.opcode
        s = lambda k, c: self.read(ins.srcs[k], c)  # noqa: E731
        comps = range(4)
        if op == R.D3DSIO_MOV:
            self.write(ins, {c: s(0, c) for c in comps})
        elif op == R.D3DSIO_ADD:
            self.write(ins, {c: add(s(0, c), s(1, c)) for c in comps})
        elif op == R.D3DSIO_SUB:
            self.write(ins, {c: sub(s(0, c), s(1, c)) for c in comps})
        elif op == R.D3DSIO_MUL:
            self.write(ins, {c: lmul(s(0, c), s(1, c)) for c in comps})
        elif op == R.D3DSIO_MAD:
            self.write(ins, {c: add(lmul(s(0, c), s(1, c)), s(2, c)) for c in comps})
        elif op == R.D3DSIO_LRP:
            self.write(ins, {c: add(lmul(s(0, c), sub(s(1, c), s(2, c))), s(2, c)) for c in comps})
        elif op == R.D3DSIO_MIN:
            self.write(ins, {c: s(0, c) if s(0, c) < s(1, c) else s(1, c) for c in comps})
        elif op == R.D3DSIO_MAX:
            self.write(ins, {c: s(0, c) if s(0, c) >= s(1, c) else s(1, c) for c in comps})
        elif op == R.D3DSIO_SLT:
            self.write(ins, {c: F(1) if s(0, c) < s(1, c) else F(0) for c in comps})
        elif op == R.D3DSIO_SGE:
            self.write(ins, {c: F(1) if s(0, c) >= s(1, c) else F(0) for c in comps})
        elif op == R.D3DSIO_FRC:
            self.write(ins, {c: sub(s(0, c), floor(s(0, c))) for c in comps})
        elif op == R.D3DSIO_ABS:
            self.write(ins, {c: abs(s(0, c)) for c in comps})
        elif op == R.D3DSIO_SGN:
            self.write(ins, {c: F(1) if s(0, c) > 0 else F(-1) if s(0, c) < 0 else F(0) for c in comps})
        elif op == R.D3DSIO_RCP:
            self.write(ins, {c: rcp(s(0, c)) for c in comps})
        elif op == R.D3DSIO_RSQ:
            self.write(ins, {c: rsq(s(0, c)) for c in comps})
        elif op in (R.D3DSIO_DP3, R.D3DSIO_DP4):
            n = 3 if op == R.D3DSIO_DP3 else 4
            v = dot([s(0, k) for k in range(n)], [s(1, k) for k in range(n)], n)
            self.write(ins, {c: v for c in comps})
        elif op in (R.D3DSIO_M4x4, R.D3DSIO_M3x3):
            n = 4 if op == R.D3DSIO_M4x4 else 3
            a = [s(0, k) for k in range(n)]
            vals = {}
            for c in range(n):
                row = self.const(ins.srcs[1].index + c)
                vals[c] = dot(a, [row[ins.srcs[1].swizzle[k]] for k in range(n)], n)
            self.write(ins, vals)
        elif op == R.D3DSIO_NRM:
            v = [s(0, k) for k in range(4)]
            f = dot(v, v, 3)
            with np.errstate(all="ignore"):
                f = F(FLT_MAX) if f == 0 else flush(F(1) / np.sqrt(f))
            self.write(ins, {c: lmul(v[c], f) for c in comps})
        elif op == R.D3DSIO_CRS:
            a = [s(0, k) for k in range(3)]
            b = [s(1, k) for k in range(3)]
            self.write(ins, {0: sub(lmul(a[1], b[2]), lmul(a[2], b[1])), 1: sub(lmul(a[2], b[0]), lmul(a[0], b[2])),
                             2: sub(lmul(a[0], b[1]), lmul(a[1], b[0]))})
        elif op == R.D3DSIO_SETP:
            self.write(ins, {c: F(1) if CMP[ins.comparison](s(0, c), s(1, c)) else F(0) for c in comps})
        elif op == R.D3DSIO_TEXKILL:          # R24: ps_2_0 and later test x, y, z and w
            reg = self.reg(ins.dst.reg_type, ins.dst.index)
            if any(x < 0 for x in reg[:4 if self.p.version.major >= 2 else 3]):
                self.killed = True
        elif op == R.D3DSIO_NOP:
            pass
        else:
            raise NotImplementedError(ins.name)


def run_lanes(program, inputs, f, i, b, n):
    """Per lane: the final registers {(reg_type, index): 4 floats} and whether it was killed."""
    results = []
    for lane in range(n):
        li = {k: v[lane] for k, v in inputs.items()}
        interp = Lane(program, f, i, b, li)
        results.append((interp.run(len(f)), interp.killed))
    return results
