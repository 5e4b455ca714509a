"""Every arithmetic instruction of the VM against values computed independently: numpy's IEEE
float32 arithmetic in the order the rules prescribe, float64 for the transcendentals, and
hand-worked values (docs/shader-arithmetic.md, rules cited as R#). Every result is also
required to be bit-identical between the native and the portable VM (vmkit.run)."""
import itertools

import numpy as np
import pytest

from vmkit import FLT_MAX, INF, NAN, SPECIALS, assert_equal_f32, bits, f32, flushed, op, run, ulp_error

X, Y = (np.array(v, dtype=np.float32) for v in zip(*itertools.product(SPECIALS, SPECIALS)))
XF, YF = flushed(X), flushed(Y)


def legacy(a, b):
    """R2, from its statement: +0 when either operand is a zero, else the IEEE product."""
    with np.errstate(all="ignore"):
        p = f32(a) * f32(b)
    return flushed(np.where((a == 0) | (b == 0), np.float32(0.0), p))


def ieee(fn, *args):
    with np.errstate(all="ignore"):
        return flushed(f32(fn(*[f32(a) for a in args])))


def test_mov_neg_abs_keep_bits():
    assert_equal_f32(op("mov", SPECIALS), flushed(SPECIALS))
    # R17: sign-bit operations
    assert np.array_equal(bits(op("neg", SPECIALS)), bits(flushed(SPECIALS)) ^ 0x80000000)
    assert np.array_equal(bits(op("abs", SPECIALS)), bits(flushed(SPECIALS)) & 0x7FFFFFFF)


def test_add_sub():
    assert_equal_f32(op("add", X, Y), ieee(np.add, XF, YF))
    assert_equal_f32(op("sub", X, Y), ieee(np.subtract, XF, YF))


def test_mul_is_legacy():
    assert_equal_f32(op("mul", X, Y), legacy(XF, YF))
    # R2 by hand: 0 * inf, inf * 0, -0 * NaN, 0 * FLT_MAX are all +0; 2 * inf stays inf
    got = op("mul", [0, INF, -0.0, 0, 2, -3], [INF, 0, NAN, FLT_MAX, INF, -0.0])
    assert_equal_f32(got, [0, 0, 0, 0, INF, 0])


def test_mad_is_legacy_then_add():
    rng = np.random.default_rng(5)
    z = rng.choice(SPECIALS, size=len(X))
    assert_equal_f32(op("mad", X, Y, z), ieee(np.add, legacy(XF, YF), flushed(z)))
    # 0 * inf + 1 = 1 (IEEE would give NaN)
    assert_equal_f32(op("mad", [0, INF], [INF, 0], [1, -2]), [1, -2])
    assert_equal_f32(op("msub", X, Y, z), ieee(np.subtract, legacy(XF, YF), flushed(z)))


def dot(pairs):
    acc = None
    for a, b in pairs:
        p = legacy(flushed(a), flushed(b))
        acc = p if acc is None else ieee(np.add, acc, p)
    return acc


@pytest.mark.parametrize("n", [2, 3, 4])
def test_dot_products_in_rule_order(n):
    rng = np.random.default_rng(n)
    a = [rng.choice(SPECIALS, 600) for _ in range(n)]
    b = [rng.choice(SPECIALS, 600) for _ in range(n)]
    want = dot(zip(a, b))
    assert_equal_f32(op("dp%d" % n, *a, *b), want)
    if n == 2:
        c = rng.choice(SPECIALS, 600)
        assert_equal_f32(op("dp2add", *a, *b, c), ieee(np.add, want, flushed(c)))
    # R3: left to right, (1e30 + 1) - 1e30 is 0 in float32, not 1
    if n == 3:
        got = op("dp3", [1e30], [1], [-1e30], [1], [1], [1])
        assert_equal_f32(got, [0.0])
        # a zero component times inf contributes +0 (R2)
        assert_equal_f32(op("dp3", [0], [1], [2], [INF], [3], [4]), [11.0])


def test_min_max_follow_operand_order():
    # R9 from the D3D9 pseudo-code
    assert_equal_f32(op("max", X, Y), np.where(XF >= YF, XF, YF))
    assert_equal_f32(op("min", X, Y), np.where(XF < YF, XF, YF))
    assert_equal_f32(op("max", [NAN, 0, -0.0], [0, NAN, 0.0]), [0, NAN, -0.0])   # src0 >= src1: src0
    assert bits(op("max", [-0.0], [0.0]))[0] == 0x80000000       # max(-0, +0) = -0
    assert_equal_f32(op("min", [NAN, 0], [0, NAN]), [0, NAN])


def test_comparisons():
    one, zero = np.float32(1), np.float32(0)
    assert_equal_f32(op("slt", X, Y), np.where(XF < YF, one, zero))
    assert_equal_f32(op("sge", X, Y), np.where(XF >= YF, one, zero))
    assert_equal_f32(op("slt", [NAN, 0], [0, NAN]), [0, 0])
    assert_equal_f32(op("sge", [NAN, 0, -0.0], [0, NAN, 0.0]), [0, 0, 1])
    z = np.resize(SPECIALS[::-1], len(X))
    assert_equal_f32(op("cmp", X, Y, z), np.where(XF >= 0, YF, flushed(z)))
    assert_equal_f32(op("cnd", X, Y, z), np.where(XF > 0.5, YF, flushed(z)))
    assert_equal_f32(op("cmp", [NAN, -0.0], [1, 1], [2, 2]), [2, 1])
    assert_equal_f32(op("cnd", [NAN, 0.5, 0.50000006], [1, 1, 1], [2, 2, 2]), [2, 2, 1])


def test_sgn():
    # R10; Wine sgn_test: sgn(-0.5, 0, 0.5) = (-1, 0, 1)
    assert_equal_f32(op("sgn", [-0.5, 0.0, 0.5, -0.0, NAN, INF, -INF, 1e-40]), [-1, 0, 1, 0, 0, 1, -1, 0])


def test_sat():
    # R11: NaN -> 0
    want = np.where(SPECIALS > 0, np.minimum(SPECIALS, 1), 0).astype(np.float32)
    want[np.isnan(SPECIALS)] = 0
    assert_equal_f32(op("sat", SPECIALS), flushed(want))
    assert_equal_f32(op("sat", [NAN, -INF, INF, 0.25, -0.0]), [0, 0, 1, 0.25, 0])


def test_rcp_rsq():
    with np.errstate(all="ignore"):
        want = np.where(flushed(SPECIALS) == 0, np.float32(FLT_MAX), f32(1) / flushed(SPECIALS))
        a = np.abs(flushed(SPECIALS))
        want_rsq = np.where(a == 0, np.float32(FLT_MAX), f32(1) / np.sqrt(a))
    assert_equal_f32(op("rcp", SPECIALS), flushed(want))
    assert_equal_f32(op("rsq", SPECIALS), flushed(want_rsq))
    # R4, R5 by hand: 0 and -0 (and a denormal, which enters as 0) give +FLT_MAX
    assert_equal_f32(op("rcp", [0.0, -0.0, 1e-40, 1, INF, -INF, NAN, 4]), [FLT_MAX, FLT_MAX, FLT_MAX, 1, 0, -0.0, NAN, 0.25])
    assert_equal_f32(op("rsq", [0.0, -0.0, 1, -4, INF, NAN, 16]), [FLT_MAX, FLT_MAX, 1, 0.5, 0, NAN, 0.25])


def test_floor_frc():
    with np.errstate(all="ignore"):
        fl = np.floor(flushed(SPECIALS))
        assert_equal_f32(op("flr", SPECIALS), fl)
        assert_equal_f32(op("frc", SPECIALS), flushed(flushed(SPECIALS) - fl))
    # R12 by hand: frc of negatives, a tiny negative rounds to 1, infinities give NaN
    assert_equal_f32(op("frc", [-0.25, -1.75, 2.5, -1e-9, INF, -INF, NAN]), [0.75, 0.25, 0.5, 1.0, NAN, NAN, NAN])
    assert bits(op("flr", [-0.0]))[0] == 0x80000000
    rng = np.random.default_rng(3)
    x = (rng.standard_normal(4000) * 10.0 ** rng.integers(-8, 9, 4000)).astype(np.float32)
    assert_equal_f32(op("flr", x), np.floor(x))


def test_exp():
    # R6: exact at integers, overflow to inf, below -126 to +0
    ints = np.arange(-126, 128, dtype=np.float32)
    assert_equal_f32(op("exp", ints), np.exp2(ints.astype(np.float64)).astype(np.float32))
    assert_equal_f32(op("exp", [128, 1000, INF, -126.5, -127, -1000, -INF, NAN]), [INF, INF, INF, 0, 0, 0, 0, NAN])
    rng = np.random.default_rng(6)
    x = np.concatenate([rng.uniform(-126, 128, 200000), rng.uniform(-1, 1, 50000)]).astype(np.float32)
    got = op("exp", x)
    assert ulp_error(got, np.exp2(x.astype(np.float64))).max() <= 2


def test_log():
    # R7: log2 |x|, -FLT_MAX at 0, exact at powers of two
    p2 = np.ldexp(np.float32(1), np.arange(-126, 128)).astype(np.float32)
    assert_equal_f32(op("log", p2), np.arange(-126, 128, dtype=np.float32))
    assert_equal_f32(op("log", -p2), np.arange(-126, 128, dtype=np.float32))
    assert_equal_f32(op("log", [0.0, -0.0, 1e-40, INF, -INF, NAN, 1.0]), [-FLT_MAX, -FLT_MAX, -FLT_MAX, INF, INF, NAN, 0])
    rng = np.random.default_rng(7)
    x = np.concatenate([np.exp2(rng.uniform(-126, 128, 200000)),
                        1 + rng.uniform(-0.01, 0.01, 50000)]).astype(np.float32)
    got = op("log", x)
    want = np.log2(x.astype(np.float64))
    assert (ulp_error(got, want) <= 3).all()


def test_pow():
    # R8 by hand
    cases = [(0, 0, 1), (0, 2, 0), (0, -2, INF), (-2, 2, 4), (-2, 3, 8), (INF, 0, 1), (NAN, 0, 1),
             (1, NAN, 1), (-1, 1e30, 1), (2, NAN, NAN), (NAN, 2, NAN), (INF, 2, INF), (INF, -2, 0),
             (4, 0.5, 2), (0.25, -0.5, 2), (1e-40, 2, 0), (2, 128, INF), (2, -127, 0)]
    x, y, want = (np.array(v, dtype=np.float32) for v in zip(*cases))
    assert_equal_f32(op("pow", x, y), want)
    # accuracy: relative error within 2^-23 (2 + 3 |y log2 |x||)
    rng = np.random.default_rng(8)
    x = np.exp2(rng.uniform(-20, 20, 100000)).astype(np.float32) * rng.choice([-1, 1], 100000).astype(np.float32)
    y = rng.uniform(-6, 6, 100000).astype(np.float32)
    got = op("pow", x, y).astype(np.float64)
    z = y.astype(np.float64) * np.log2(np.abs(x.astype(np.float64)))
    want = np.exp2(z)
    keep = (np.abs(z) < 120)
    rel = np.abs(got[keep] - want[keep]) / want[keep]
    assert (rel <= 2.0 ** -23 * (2 + 3 * np.abs(z[keep]))).all()
    # the specular highlight: pow(max(dot, 0), 8) with dot = 0 on every pixel facing away
    assert_equal_f32(op("pow", [0.0, 0.5, 1.0], [8, 8, 8]), [0, 0.00390625, 1])


def test_sincos():
    # R13: .x = cos, .y = sin; accurate within 2^-21 on [-pi, pi]
    x = np.linspace(-np.pi, np.pi, 100001).astype(np.float32)
    c, s = op("sincos", x, nout=2)
    xd = x.astype(np.float64)
    assert np.abs(c - np.cos(xd)).max() <= 2.0 ** -21
    assert np.abs(s - np.sin(xd)).max() <= 2.0 ** -21
    c, s = op("sincos", [0.0, INF, -INF, NAN, 1e30], nout=2)
    assert_equal_f32(c, [1, NAN, NAN, NAN, 1])
    assert_equal_f32(s, [0, NAN, NAN, NAN, 0])
    # beyond [-pi, pi]: finite, within [-1, 1], and still close for moderate angles
    x = np.linspace(-1000, 1000, 20001).astype(np.float32)
    c, s = op("sincos", x, nout=2)
    assert np.abs(c).max() <= 1 and np.abs(s).max() <= 1
    assert np.abs(s - np.sin(x.astype(np.float64))).max() <= 1e-4


def test_nrm3_and_factor():
    rng = np.random.default_rng(9)
    v = [rng.choice(SPECIALS, 900) for _ in range(3)]
    vf = [flushed(c) for c in v]
    f = dot(zip(vf, vf))
    with np.errstate(all="ignore"):
        s = np.where(f == 0, np.float32(FLT_MAX), f32(1) / np.sqrt(f))
    assert_equal_f32(op("nrmf", *v), flushed(s))
    d = op("nrm3", *v, nout=3)
    for k in range(3):
        assert_equal_f32(d[k], legacy(vf[k], s))
    # R14 by hand (Wine test_nrm_instruction): nrm 0 = 0, nrm (2, 0, 0) = (1, 0, 0)
    d = op("nrm3", [0, 2, 1e20], [0, 0, 1e20], [0, 0, 0], nout=3)
    assert_equal_f32(np.array(d)[:, 0], [0, 0, 0])
    assert_equal_f32(np.array(d)[:, 1], [1, 0, 0])
    assert_equal_f32(np.array(d)[:, 2], [0, 0, 0])      # dp3 overflows to inf: rsq(inf) = 0


def test_crs_lrp():
    rng = np.random.default_rng(10)
    a = [rng.choice(SPECIALS, 700) for _ in range(3)]
    b = [rng.choice(SPECIALS, 700) for _ in range(3)]
    af, bf = [flushed(c) for c in a], [flushed(c) for c in b]
    d = op("crs", *a, *b, nout=3)
    for k, (i, j) in enumerate([(1, 2), (2, 0), (0, 1)]):
        assert_equal_f32(d[k], ieee(np.subtract, legacy(af[i], bf[j]), legacy(af[j], bf[i])))
    c = rng.choice(SPECIALS, 700)
    assert_equal_f32(op("lrp", a[0], b[0], c), ieee(np.add, legacy(af[0], ieee(np.subtract, bf[0], flushed(c))), flushed(c)))
    assert_equal_f32(op("lrp", [0.25, 0, 1], [4, INF, 3], [0, 5, 1]), [1, 5, 3])


def test_lit():
    # R15, the D3D9 pseudo-code
    x = [1, -1, 0.5, 0.5, 0.5, NAN, 2, 1, 1]
    y = [0.5, 0.5, -1, 0, 0.9, 1, 0.5, 0.5, 1.1]
    w = [2, 2, 2, 2, 1000, 1, NAN, 0, -1000]
    ly, lz = op("lit", x, y, w, nout=2)
    assert_equal_f32(ly, [1, 0, 0.5, 0.5, 0.5, 0, 2, 1, 1])
    p = np.float64(np.float32(127.9961))
    want_z = np.array([0.25, 0, 0, 0, 0.9 ** p, 0, NAN, 1, 1.1 ** -p])
    assert np.allclose(lz, want_z, rtol=2e-5, atol=0, equal_nan=True)   # powers clamped to +-127.9961


def test_mova():
    # R19 - Wine test_mova: vs_2_0 mova rounds, vs_1_1 mov to a0 floors
    x = [-2.4, -1.6, -0.4, 0.4, 1.6, 2.4, -1.5, 1.5, 0.5, -0.5, 0.49999997, 2.5]
    got = op("mova", x).view(np.int32)
    assert list(got) == [-2, -2, 0, 0, 2, 2, -2, 2, 1, -1, 0, 3]
    got = op("movaf", x).view(np.int32)
    assert list(got) == [-3, -2, -1, 0, 1, 2, -2, 1, 0, -1, 0, 2]
    bad = op("mova", [NAN, INF, 1e30]).view(np.int32)
    assert (bad < -(1 << 29)).all()                   # an index no constant array has


@pytest.mark.parametrize("name,fn", [("setgt", np.greater), ("setge", np.greater_equal), ("setlt", np.less),
                                     ("setle", np.less_equal), ("seteq", np.equal), ("setne", np.not_equal)])
def test_setp_masks(name, fn):
    got = op(name, X, Y).view(np.int32)
    assert np.array_equal(got, np.where(fn(XF, YF), -1, 0))


def test_mask_logic_and_select():
    a = np.array([-1, 0, -1, 0], dtype=np.int32).view(np.float32)
    b = np.array([-1, -1, 0, 0], dtype=np.int32).view(np.float32)
    assert list(op("mnot", a).view(np.int32)) == [0, -1, 0, -1]
    assert list(op("mand", a, b).view(np.int32)) == [-1, 0, 0, 0]
    assert list(op("mor", a, b).view(np.int32)) == [-1, -1, -1, 0]
    assert_equal_f32(op("sel", a, [1, 2, 3, 4], [5, 6, 7, 8]), [1, 6, 3, 8])


def test_constants_and_literals_keep_negative_zero():
    # found by the lane oracle: a broadcast written as 0 + x turned -0 into +0
    out, _ = run(".body\n movi r0, -0.0\n ldc r1, c0.y\n max r2, r1, r3\n end", {3: [-5.0]}, [0, 1, 2],
                 f=[[0.0, -0.0, 0, 0]])
    assert list(bits(out[:, 0])) == [0x80000000, 0x80000000, 0x80000000]
