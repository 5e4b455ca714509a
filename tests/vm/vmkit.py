"""Helpers for the shader VM tests: run a program on both instantiations (native and portable)
and insist on the same bits; special values; float32 ulp distances."""
import numpy as np

from d3d9emu.vm import Program

F32 = np.float32
FLT_MAX = float(np.finfo(np.float32).max)
FLT_MIN = float(np.finfo(np.float32).tiny)       # 2^-126
INF = float("inf")
NAN = float("nan")

# values every op is tried on: signed zeros, small and large, powers of two, the float limits,
# denormals (R1: they enter as zeros), infinities, NaN
SPECIALS = np.array([0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 2.0, 3.5, -7.25, 0.1, 1e-30, -1e-30, 1e30, -1e30,
                     FLT_MAX, -FLT_MAX, FLT_MIN, -FLT_MIN, 1e-40, -1e-40, INF, -INF, NAN, 127.5, 128.0,
                     -126.0, -127.0, 100.0, 3.14159265, -3.14159265, 0.49999997, 1.5],
                    dtype=np.float32)


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float32).view(np.uint32)


def same_bits(a, b):
    return np.array_equal(bits(a), bits(b))


def canonical_nans(a):
    b = bits(a).copy()
    b[np.isnan(np.asarray(a, dtype=np.float32))] = 0x7FC00000
    return b


def run(program, inputs=(), outputs=(), nan_payloads=True, **kw):
    """Run on the native and the portable VM; assert identical bits (with nan_payloads=False,
    NaNs of any payload count as equal: which NaN survives when two meet is the FPU's choice of
    operand order, and D3D9 cannot observe it); return (outputs, kill)."""
    if isinstance(program, str):
        program = Program.from_text(program, nregs=kw.pop("nregs", None))
    out_n, kill_n = program.run(inputs, outputs, **kw)
    out_p, kill_p = program.run(inputs, outputs, portable=True, **kw)
    if nan_payloads:
        assert same_bits(out_n, out_p), "native and portable VMs differ"
    else:
        assert np.array_equal(canonical_nans(out_n), canonical_nans(out_p)), "native and portable VMs differ"
    assert np.array_equal(kill_n, kill_p)
    return out_n, kill_n


def op(name, *args, nout=1, **kw):
    """Results of one VM instruction whose operands are nout destinations then the sources
    (arrays, broadcast to a common length)."""
    args = [np.atleast_1d(np.asarray(a, dtype=np.float32)) for a in args]
    n = max(len(a) for a in args) if args else 16
    srcs = list(range(nout, nout + len(args)))
    text = ".body\n    %s %s\n    end\n" % (name, ", ".join("r%d" % r for r in list(range(nout)) + srcs))
    out, _ = run(text, {r: np.broadcast_to(a, (n,)) for r, a in zip(srcs, args)}, list(range(nout)), n=n, **kw)
    return out[0] if nout == 1 else tuple(out)


def f32(x):
    return np.asarray(x, dtype=np.float32)


def flushed(x):
    """R1 on float32 values: zero exponent -> zero of the same sign."""
    b = bits(x).copy()
    tiny = (b & 0x7F800000) == 0
    b[tiny] &= 0x80000000
    return b.view(np.float32)


def ulp_error(got, want):
    """|got - want| in units of the float32 spacing at want (float64 want)."""
    got = np.asarray(got, dtype=np.float64)
    want = np.asarray(want, dtype=np.float64)
    spacing = np.spacing(np.abs(want).astype(np.float32)).astype(np.float64)
    return np.abs(got - want) / spacing


def assert_equal_f32(got, want):
    """Bitwise float32 equality, NaN matching NaN and +0 distinct from -0."""
    got = np.asarray(got, dtype=np.float32)
    want = np.asarray(want, dtype=np.float32)
    gn, wn = np.isnan(got), np.isnan(want)
    assert np.array_equal(gn, wn), "NaN positions differ: got %s want %s" % (got[gn != wn], want[gn != wn])
    g, w = bits(got)[~gn], bits(want)[~wn]
    bad = g != w
    assert not bad.any(), "got %s, want %s" % (got[~gn][bad], want[~wn][bad])
