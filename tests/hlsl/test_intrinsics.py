"""Every intrinsic the compiler supports, the conversions and the swizzle / write-mask forms,
compiled for vs_2_0, vs_3_0, ps_2_0 and ps_3_0 and run over 64 lanes of inputs that vary per
vertex or pixel (TEXCOORD0..2: nothing to fold) on the reference device's executor (float64)
and on the C shader VM (d3d9emu/vm, the C device's engine: float32, so 1e-5 relative more),
against numpy float64. The same expressions with uniform inputs (constant registers) and with
literals (constant folding, which computes in float32 by the same rules) agree too.

Tolerances: exact operations to float32 rounding of the inputs (1e-6 relative); sin and cos
are a range reduction and a polynomial (error below 3e-5, docs/hlsl.md), asin/acos/atan/atan2
the Abramowitz & Stegun approximations 4.4.45 (6.7e-5) and 4.4.49 (1e-5, 2e-5 after atan2's
quadrant fix), exp/log/pow the shader's exp2/log2 (1e-6 relative on REF)."""
import numpy as np
import pytest

from runner import Program

PROFILES = ["vs_2_0", "vs_3_0", "ps_2_0", "ps_3_0"]
N = 64
RNG_SEED = 11


def general(rng):
    return rng.uniform(-2.0, 2.0, (N, 4)).round(3)


def positive(rng):
    return rng.uniform(0.05, 3.0, (N, 4)).round(3)


def unit(rng):
    return rng.uniform(-0.99, 0.99, (N, 4)).round(3)


def small_ints(rng):
    return rng.integers(-3, 4, (N, 4)).astype(np.float64)


def away_from_zero(rng):
    v = rng.uniform(0.3, 2.5, (N, 4)).round(3)
    return v * rng.choice([-1.0, 1.0], (N, 4))


def nonzero_ints(rng):
    """Values that truncate to +-1..3 (int divisors)."""
    return (rng.integers(1, 4, (N, 4)) + rng.choice([0.0, 0.25, 0.5], (N, 4))) * rng.choice([-1.0, 1.0], (N, 4))


def off_half(rng):
    """Values whose fraction keeps clear of .5 and of integers (round, floor, ... at ties)."""
    v = rng.integers(-4, 4, (N, 4)) + rng.choice([0.1, 0.3, 0.7, 0.9], (N, 4))
    return v.astype(np.float64)


def dot4(a, b):
    return np.sum(a * b, -1, keepdims=True)


def bcast(v):
    """(N,) or (N, 1) to (N, 4): a scalar result assigned to a float4."""
    return np.broadcast_to(np.asarray(v, np.float64).reshape(N, 1), (N, 4))


def vec3_0(v):
    return np.concatenate([v[:, :3], np.zeros((N, 1))], 1)


def normalize(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def reflect(i, n):
    return i - 2 * dot4(i, n) * n


def refract(i, n, eta):
    c = dot4(n, i)
    k = 1 - eta * eta * (1 - c * c)
    return np.where(k < 0, 0.0, eta * i - (eta * c + np.sqrt(np.maximum(k, 0))) * n)


def lit(ndl, ndh, m):
    spec = np.where((ndl < 0) | (ndh < 0), 0.0, np.abs(ndh) ** m)
    return np.stack([np.ones_like(ndl), np.maximum(ndl, 0), spec, np.ones_like(ndl)], -1)


def smoothstep(a, b, x):
    t = np.clip((x - a) / (b - a), 0, 1)
    return t * t * (3 - 2 * t)


def mat(rows):
    return np.stack(rows, 1)           # (N, k, k): row r is rows[r]


TRIG, ASIN, ATAN = 5e-5, 1e-4, 3e-5

# name: (expression returning float4, numpy of x, y, z, input domains (x, y, z), tolerance)
CASES = {
    "abs": ("abs(x)", lambda x, y, z: np.abs(x), (general,), 0),
    "acos": ("acos(x)", lambda x, y, z: np.arccos(x), (unit,), ASIN),
    "all": ("all(x) ? 1.0f : -1.0f", lambda x, y, z: bcast(np.where((x != 0).all(1, keepdims=True), 1.0, -1.0)),
            (small_ints,), 0),
    "all_vector": ("float4(all(x.xy), all(x.zw), all(x), all(x.x))", lambda x, y, z: np.stack(
        [(x[:, :2] != 0).all(1), (x[:, 2:] != 0).all(1), (x != 0).all(1), x[:, 0] != 0], 1) * 1.0, (small_ints,), 0),
    "any": ("float4(any(x.xy), any(x.zw), any(x), any(x.w))", lambda x, y, z: np.stack(
        [(x[:, :2] != 0).any(1), (x[:, 2:] != 0).any(1), (x != 0).any(1), x[:, 3] != 0], 1) * 1.0, (small_ints,), 0),
    "asin": ("asin(x)", lambda x, y, z: np.arcsin(x), (unit,), ASIN),
    "atan": ("atan(x * 3)", lambda x, y, z: np.arctan(x * 3), (general,), ATAN),
    "atan2": ("atan2(x, y)", lambda x, y, z: np.arctan2(x, y), (general, away_from_zero), ATAN),
    "ceil": ("ceil(x)", lambda x, y, z: np.ceil(x), (off_half,), 0),
    "clamp": ("clamp(x, min(y, z), max(y, z))", lambda x, y, z: np.clip(x, np.minimum(y, z), np.maximum(y, z)),
              (general, general, general), 0),
    "cos": ("cos(x * 2)", lambda x, y, z: np.cos(2 * x), (general,), TRIG),
    "cross": ("float4(cross(x.xyz, y.xyz), 1)", lambda x, y, z: np.c_[np.cross(x[:, :3], y[:, :3]), np.ones(N)],
              (general, general), 0),
    "degrees": ("degrees(x)", lambda x, y, z: np.degrees(x), (general,), 0),
    "determinant2": ("determinant(float2x2(x.xy, y.xy))", lambda x, y, z: bcast(np.linalg.det(mat([x[:, :2], y[:, :2]]))),
                     (general, general), 0),
    "determinant3": ("determinant(float3x3(x.xyz, y.xyz, z.xyz))",
                     lambda x, y, z: bcast(np.linalg.det(mat([x[:, :3], y[:, :3], z[:, :3]]))),
                     (general, general, general), 0),
    "determinant4": ("determinant(float4x4(x, y, z, x.wzyx))",
                     lambda x, y, z: bcast(np.linalg.det(mat([x, y, z, x[:, ::-1]]))), (general, general, general), 0),
    "distance": ("float4(distance(x, y), distance(x.xyz, y.xyz), distance(x.xy, y.xy), distance(x.x, y.x))",
                 lambda x, y, z: np.stack([np.linalg.norm(x - y, axis=1), np.linalg.norm(x[:, :3] - y[:, :3], axis=1),
                                           np.linalg.norm(x[:, :2] - y[:, :2], axis=1), np.abs(x[:, 0] - y[:, 0])], 1),
                 (general, general), 0),
    "dot": ("float4(dot(x, y), dot(x.xyz, y.xyz), dot(x.xy, y.xy), dot(x.w, y.w))",
            lambda x, y, z: np.stack([(x * y).sum(1), (x[:, :3] * y[:, :3]).sum(1), (x[:, :2] * y[:, :2]).sum(1),
                                      x[:, 3] * y[:, 3]], 1), (general, general), 0),
    "exp": ("exp(x)", lambda x, y, z: np.exp(x), (general,), 0),
    "exp2": ("exp2(x)", lambda x, y, z: np.exp2(x), (general,), 0),
    "faceforward": ("faceforward(x, y, z)", lambda x, y, z: np.where(dot4(y, z) < 0, x, -x),
                    (general, general, general), 0),
    "floor": ("floor(x)", lambda x, y, z: np.floor(x), (off_half,), 0),
    "fmod": ("fmod(x, y)", lambda x, y, z: np.fmod(x, y), (general, away_from_zero), 0),
    "frac": ("frac(x)", lambda x, y, z: x - np.floor(x), (general,), 0),
    "length": ("float4(length(x), length(x.xyz), length(x.xy), length(x.z))",
               lambda x, y, z: np.stack([np.linalg.norm(x, axis=1), np.linalg.norm(x[:, :3], axis=1),
                                         np.linalg.norm(x[:, :2], axis=1), np.abs(x[:, 2])], 1), (general,), 0),
    "lerp": ("lerp(x, y, z)", lambda x, y, z: x + z * (y - x), (general, general, unit), 0),
    "lit": ("lit(x.x, x.y, abs(x.z) * 8)", lambda x, y, z: lit(x[:, 0], x[:, 1], np.abs(x[:, 2]) * 8),
            (unit,), 0),
    "log": ("log(x)", lambda x, y, z: np.log(x), (positive,), 0),
    "log10": ("log10(x)", lambda x, y, z: np.log10(x), (positive,), 0),
    "log2": ("log2(x)", lambda x, y, z: np.log2(x), (positive,), 0),
    "max": ("max(x, y)", lambda x, y, z: np.maximum(x, y), (general, general), 0),
    "min": ("min(x, y)", lambda x, y, z: np.minimum(x, y), (general, general), 0),
    "modf": ("modf(x, y) + y * 10", lambda x, y, z: (x - np.trunc(x)) + np.trunc(x) * 10, (off_half,), 0),
    "mul": ("mul(x, float4x4(y, z, x, y * z)) + float4(mul(float3x3(x.xyz, y.xyz, z.xyz), z.xyz), mul(x.x, y.y))",
            lambda x, y, z: np.einsum("ni,nij->nj", x, mat([y, z, x, y * z])) + np.c_[
                np.einsum("nij,nj->ni", mat([x[:, :3], y[:, :3], z[:, :3]]), z[:, :3]), x[:, 0] * y[:, 1]],
            (general, general, general), 0),
    "normalize": ("normalize(x) + float4(normalize(x.xyz), 0) + float4(normalize(x.xy), 0, 0)",
                  lambda x, y, z: normalize(x) + vec3_0(np.c_[normalize(x[:, :3]), np.zeros(N)]) +
                  np.c_[normalize(x[:, :2]), np.zeros((N, 2))], (away_from_zero,), 0),
    "pow": ("pow(x, y)", lambda x, y, z: x ** y, (positive, general), 0),
    "radians": ("radians(x * 90)", lambda x, y, z: np.radians(90 * x), (general,), 0),
    "reflect": ("reflect(x, normalize(y))", lambda x, y, z: reflect(x, normalize(y)), (general, away_from_zero), 0),
    "refract": ("float4(refract(normalize(x.xyz), normalize(y.xyz), 0.7f), 1)",
                lambda x, y, z: np.c_[refract(normalize(x[:, :3]), normalize(y[:, :3]), 0.7), np.ones(N)],
                (away_from_zero, away_from_zero), 0),
    "round": ("round(x)", lambda x, y, z: np.round(x), (off_half,), 0),
    "rsqrt": ("rsqrt(x)", lambda x, y, z: 1 / np.sqrt(x), (positive,), 0),
    "saturate": ("saturate(x)", lambda x, y, z: np.clip(x, 0, 1), (general,), 0),
    "sign": ("sign(x)", lambda x, y, z: np.sign(x), (small_ints,), 0),
    "sin": ("sin(x * 2)", lambda x, y, z: np.sin(2 * x), (general,), TRIG),
    "sincos": ("sincos_both(x)", lambda x, y, z: np.sin(x) + 3 * np.cos(x), (general,), 4 * TRIG),
    "smoothstep": ("smoothstep(-0.5f, 0.75f, x) + smoothstep(y, y + 1, x)",
                   lambda x, y, z: smoothstep(-0.5, 0.75, x) + smoothstep(y, y + 1, x), (general, general), 0),
    "sqrt": ("sqrt(x)", lambda x, y, z: np.sqrt(x), (positive,), 0),
    "step": ("step(y, x)", lambda x, y, z: (x >= y) * 1.0, (small_ints, small_ints), 0),
    "tan": ("tan(x * 0.5f)", lambda x, y, z: np.tan(0.5 * x), (general,), 4 * TRIG),
    "transpose": ("mul(x, transpose(float4x4(y, z, x, y + z)))",
                  lambda x, y, z: np.einsum("ni,nji->nj", x, mat([y, z, x, y + z])), (general, general, general), 0),
    "trunc": ("trunc(x)", lambda x, y, z: np.trunc(x), (off_half,), 0),
}

HELPERS = """
float4 sincos_both(float4 a) { float4 s, c; sincos(a, s, c); return s + 3 * c; }
"""


def source(expr, profile, uniform=False):
    if uniform:                  # locals initialised from uniforms (a uniform is read-only)
        head = "float4 ux, uy, uz;\n" + HELPERS
        init = "float4 x = ux, y = uy, z = uz; "
        if profile.startswith("vs"):
            return head + "float4 main(float4 p : POSITION, out float4 r : TEXCOORD3) : POSITION " \
                          "{ %sr = %s; return p; }" % (init, expr)
        return head + "float4 main(float4 t : TEXCOORD0) : COLOR { %sreturn t.x * 0 + (%s); }" % (init, expr)
    if profile.startswith("vs"):
        return HELPERS + "float4 main(float4 x : TEXCOORD0, float4 y : TEXCOORD1, float4 z : TEXCOORD2, " \
                         "out float4 r : TEXCOORD3) : POSITION { r = %s; return x; }" % expr
    return HELPERS + "float4 main(float4 x : TEXCOORD0, float4 y : TEXCOORD1, float4 z : TEXCOORD2) : COLOR " \
                     "{ return %s; }" % expr


def inputs(domains, seed):
    rng = np.random.default_rng(seed)
    vals = [d(rng) for d in domains] + [general(rng) for _ in range(3 - len(domains))]
    return [v.astype(np.float32).astype(np.float64) for v in vals]


def output_of(profile):
    return "TEXCOORD3" if profile.startswith("vs") else "COLOR0"


ENGINES = ["ref", "vm"]
VM_RELATIVE = 1e-5          # float32 arithmetic: a few roundings of 2^-24 per operation


def check(got, want, tol, label, vm=False):
    want = np.broadcast_to(want, got.shape)
    assert np.isfinite(want).all(), "%s: the test's inputs leave the function's domain" % label
    err = np.abs(got - want)
    allowed = tol + (VM_RELATIVE if vm else 2e-6) * np.maximum(1.0, np.abs(want))
    bad = np.nonzero(~(err <= allowed).all(1))[0]             # NaN fails too
    assert not len(bad), "%s: lane %d got %s want %s" % (label, bad[0], got[bad[0]], want[bad[0]])


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("name", sorted(CASES))
def test_intrinsic(name, profile, engine):
    expr, fn, domains, tol = CASES[name]
    x, y, z = inputs(domains, RNG_SEED)
    prog = Program(source(expr, profile), profile)
    vm = engine == "vm"
    out = prog.run({"TEXCOORD0": x, "TEXCOORD1": y, "TEXCOORD2": z}, vm=vm)[output_of(profile)]
    check(out, fn(x, y, z), tol, "%s %s %s" % (name, profile, engine), vm)


@pytest.mark.parametrize("profile", ["vs_2_0", "ps_3_0"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_intrinsic_on_uniforms(name, profile):
    """The inputs in constant registers (one lane per set of values: 4 sets)."""
    expr, fn, domains, tol = CASES[name]
    x, y, z = inputs(domains, RNG_SEED + 1)
    prog = Program(source(expr, profile, uniform=True), profile)
    for k in range(4):
        out = prog.run({"POSITION0": np.zeros((1, 4)), "TEXCOORD0": np.zeros((1, 4))},
                       {"ux": x[k], "uy": y[k], "uz": z[k]}, n=1)[output_of(profile)]
        want = fn(*(np.repeat(v[k:k + 1], N, 0) for v in (x, y, z)))[:1]
        check(out, want, tol, "%s %s uniforms" % (name, profile))


def _literal(v):
    return "float4(%s)" % ", ".join(repr(float(c)) + "f" for c in v)


@pytest.mark.parametrize("name", sorted(CASES))
def test_intrinsic_folded(name):
    """Literal arguments: the compiler folds the expression to a constant (float32, by the
    rules of docs/shader-arithmetic.md); the program only moves it."""
    expr, fn, domains, tol = CASES[name]
    x, y, z = inputs(domains, RNG_SEED + 2)
    for k in range(2):
        src = HELPERS + "float4 main() : COLOR { float4 x = %s, y = %s, z = %s; return %s; }" % (
            _literal(x[k]), _literal(y[k]), _literal(z[k]), expr)
        prog = Program(src, "ps_2_0")
        arith = [i for i in prog.program.code if i.name not in ("mov", "end")]
        out = prog.run({}, n=1)["COLOR0"]
        want = fn(*(np.repeat(v[k:k + 1], N, 0) for v in (x, y, z)))[:1]
        check(out, want, tol, "%s folded" % name)
        assert len(arith) <= 1, "%s: not folded (%d instructions)" % (name, len(arith))


# ---------------------------------------------------------------- conversions, swizzles, masks
def int_div(a, b):
    return np.trunc(a / b)


# name: (statements leaving a float4 in r, numpy of x, y, z, domains)
STATEMENTS = {
    "float_to_int_truncates": ("int4 i = (int4)x; r = i;", lambda x, y, z: np.trunc(x), (off_half,)),
    "int_arithmetic": ("int4 i = (int4)(x * 3); int4 j = (int4)y; r = i * j + i - j;",
                       lambda x, y, z: np.trunc(3 * x) * np.trunc(y) + np.trunc(3 * x) - np.trunc(y),
                       (off_half, off_half)),
    "int_division": ("int4 i = (int4)(x * 4); int4 j = (int4)y; r = i / j;",
                     lambda x, y, z: int_div(np.trunc(4 * x), np.trunc(y)), (small_ints, nonzero_ints)),
    "int_modulo": ("int4 i = (int4)(x * 4); int4 j = (int4)y; r = i % j;",
                   lambda x, y, z: np.fmod(np.trunc(4 * x), np.trunc(y)), (small_ints, nonzero_ints)),
    "int_scalar_to_vector": ("int k = (int)x.x; r = float4(k, k * 2, -k, k + 1);",
                             lambda x, y, z: np.trunc(x[:, :1]) * [1, 2, -1, 1] + [0, 0, 0, 1], (off_half,)),
    "float_modulo": ("r = x % y;", lambda x, y, z: np.fmod(x, y), (general, away_from_zero)),
    "bool_from_float": ("bool4 b = (bool4)x; r = b;", lambda x, y, z: (x != 0) * 1.0, (small_ints,)),
    "bool_to_float_arith": ("r = (x > y) * 2 + (x == y);", lambda x, y, z: (x > y) * 2.0 + (x == y), (small_ints, small_ints)),
    "comparisons": ("r = float4(x.x < y.x, x.y <= y.y, x.z > y.z, x.w >= y.w) + 2 * float4(x.xy != y.xy, x.zw == y.zw);",
                    lambda x, y, z: np.c_[x[:, 0] < y[:, 0], x[:, 1] <= y[:, 1], x[:, 2] > y[:, 2], x[:, 3] >= y[:, 3]]
                    + 2.0 * np.c_[x[:, :2] != y[:, :2], x[:, 2:] == y[:, 2:]], (small_ints, small_ints)),
    "logical": ("r = float4((x && y).xy, (x || y).zw) + 2 * !x;",
                lambda x, y, z: np.c_[(x != 0) & (y != 0), (x != 0) | (y != 0)][:, [0, 1, 6, 7]] + 2.0 * (x == 0),
                (small_ints, small_ints)),
    "ternary_per_component": ("r = x > y ? x : y * 2;", lambda x, y, z: np.where(x > y, x, 2 * y), (small_ints, small_ints)),
    "scalar_broadcast": ("r = x.y; r += (float4)y.z + z.w;", lambda x, y, z: x[:, 1:2] + y[:, 2:3] + z[:, 3:4] + 0 * x,
                         (general, general, general)),
    "truncation_float4_to_float3": ("float3 t = x; float2 u = y; r = float4(t, u.y);",
                                    lambda x, y, z: np.c_[x[:, :3], y[:, 1]], (general, general)),
    "half_is_float": ("half4 h = x; half s = y.x; r = h * s;", lambda x, y, z: x * y[:, :1], (general, general)),
    "swizzles": ("r = x.wzyx + y.xxyy - z.rgba.abgr + x.zyx.yxz.xxyy;",
                 lambda x, y, z: x[:, ::-1] + y[:, [0, 0, 1, 1]] - z[:, ::-1] + x[:, [1, 1, 2, 2]],
                 (general, general, general)),
    "constructors": ("r = float4(x.xy, y.zw) + float4(z.x, float2(x.w, y.y), 1) + float4(x.xyz, 2);",
                     lambda x, y, z: np.c_[x[:, :2], y[:, 2:]] + np.c_[z[:, 0], x[:, 3], y[:, 1], np.ones(N)]
                     + np.c_[x[:, :3], 2 * np.ones(N)], (general, general, general)),
    "write_masks": ("r = 0; r.zw = x.xy; r.x = y.w; r.y = z.z;",
                    lambda x, y, z: np.c_[y[:, 3], z[:, 2], x[:, 0], x[:, 1]], (general, general, general)),
    "swizzled_destination": ("r = z; r.yx = x.xy; r.wz += y.xy; r.xyz *= y.x;",
                             lambda x, y, z: np.c_[(np.c_[x[:, 1], x[:, 0], z[:, 2] + y[:, 1]]) * y[:, :1],
                                                   z[:, 3] + y[:, 0]], (general, general, general)),
    "compound_assignments": ("r = x; r += y; r -= z * 0.5; r *= 2; r /= y;",
                             lambda x, y, z: (x + y - 0.5 * z) * 2 / y, (general, away_from_zero, general)),
    "increments": ("float4 a = x; a++; float4 b = a--; r = a + b * 10 + (++a) * 100;",
                   lambda x, y, z: x + (x + 1) * 10 + (x + 1) * 100, (general,)),
    "matrix_elements": ("float4x4 m = float4x4(x, y, z, x * y); r = m[2] + m._m01_m10_m22_m33 + "
                        "float4(m._11, m[3].w, m[1][2], m._44);",
                        lambda x, y, z: z + np.c_[x[:, 1], y[:, 0], z[:, 2], x[:, 3] * y[:, 3]]
                        + np.c_[x[:, 0], x[:, 3] * y[:, 3], y[:, 2], x[:, 3] * y[:, 3]], (general, general, general)),
    "matrix_row_write": ("float3x3 m = (float3x3)0; m[1] = x.xyz; m._m02 = y.w; m[2].yz = z.xy; "
                         "r = float4(mul(y.xyz, m), m._33);",
                         lambda x, y, z: np.c_[np.einsum("ni,nij->nj", y[:, :3], mat(
                             [np.c_[np.zeros(N), np.zeros(N), y[:, 3]], x[:, :3], np.c_[np.zeros(N), z[:, :2]]])),
                             z[:, 1]], (general, general, general)),
    "matrix_arithmetic": ("float2x2 a = float2x2(x.xy, x.zw), b = float2x2(y.xy, y.zw); float2x2 c = a * b + a; "
                          "r = float4(c[0], c[1]);", lambda x, y, z: x * y + x, (general, general)),
    "vector_from_matrix_cast": ("float4x4 m = float4x4(x, y, z, x); float3x3 t = (float3x3)m; "
                                "r = float4(t[0] + t[2], t._22);",
                                lambda x, y, z: np.c_[x[:, :3] + z[:, :3], y[:, 1]], (general, general, general)),
    "array_locals": ("float4 a[3] = { x, y, z }; r = a[0] + a[2] * 2; a[1].zw = x.xy; r += a[1];",
                     lambda x, y, z: x + 2 * z + np.c_[y[:, :2], x[:, :2]], (general, general, general)),
}


def statements_source(body, profile):
    if profile.startswith("vs"):
        return "float4 main(float4 x : TEXCOORD0, float4 y : TEXCOORD1, float4 z : TEXCOORD2, " \
               "out float4 o : TEXCOORD3) : POSITION { float4 r; %s o = r; return x; }" % body
    return "float4 main(float4 x : TEXCOORD0, float4 y : TEXCOORD1, float4 z : TEXCOORD2) : COLOR " \
           "{ float4 r; %s return r; }" % body


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("name", sorted(STATEMENTS))
def test_conversions_swizzles_masks(name, profile, engine):
    body, fn, domains = STATEMENTS[name]
    x, y, z = inputs(domains, RNG_SEED + 3)
    prog = Program(statements_source(body, profile), profile)
    vm = engine == "vm"
    out = prog.run({"TEXCOORD0": x, "TEXCOORD1": y, "TEXCOORD2": z}, vm=vm)[output_of(profile)]
    check(out, fn(x, y, z), 0, "%s %s %s" % (name, profile, engine), vm)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("profile", ["vs_2_0", "ps_2_x", "vs_3_0", "ps_3_0"])
@pytest.mark.parametrize("flag", [False, True])
def test_sin_used_inside_and_after_a_static_branch(profile, flag, engine):
    # sin(x.x) is used first inside `if (gFlag)` (if b0 on these profiles), then after it: its
    # code must run whether or not the branch is taken (it once went inside the branch)
    body = "float s = sin(x.x); float4 r = x; if (gFlag) r = r * s; r += s;"
    if profile.startswith("vs"):
        src = "bool gFlag;\nfloat4 main(float4 x : TEXCOORD0, out float4 o : TEXCOORD3) : POSITION { %s o = r; " \
              "return x; }" % body
    else:
        src = "bool gFlag;\nfloat4 main(float4 x : TEXCOORD0) : COLOR { %s return r; }" % body
    x = inputs((general,), 5)[0]
    out = Program(src, profile).run({"TEXCOORD0": x}, {"gFlag": flag}, vm=engine == "vm")[output_of(profile)]
    s = np.sin(x[:, :1])
    check(out, (x * s if flag else x) + s, TRIG, profile, engine == "vm")


def test_vector_trig_fits_ps_2_0():
    # one polynomial chain for four components (fxc's sincos macro takes 8 slots per component)
    from d3d9emu import D3DXDisassembleShader
    for expr, most in (("sin(x)", 16), ("sincos_both(x)", 36), ("tan(x)", 40)):
        tokens = Program(source(expr, "ps_2_0"), "ps_2_0").tokens
        text = str(D3DXDisassembleShader(tokens.tobytes(), False, None))
        slots = int(text.split("approximately ")[1].split()[0])
        assert slots <= most, (expr, slots)


def test_the_lectures_shaders_stay_compact():
    # mul + add fuse into mad (D3D9 rounds mad's product and sum apart, R3, so the result is
    # the same) and -v of a gathered v negates the operand instead of gathering again
    from d3d9emu import D3DXCompileShaderFromFile, D3DXDisassembleShader
    import os
    fx = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "samples", "fx")
    for name, entry, profile, most in (("pointlight", "PointLightVS", "vs_2_0", 49), ("spotlight", "SpotlightVS",
                                       "vs_2_0", 55), ("phong", "PhongPS", "ps_2_0", 28)):
        buf, _, _ = D3DXCompileShaderFromFile(os.path.join(fx, name + ".fx"), None, None, entry, profile, 0)
        text = str(D3DXDisassembleShader(buf.GetBufferPointer(), False, None))
        slots = int(text.split("approximately ")[1].split()[0])
        assert slots <= most, (entry, slots)
        assert "mov r3.x, -r" not in text
