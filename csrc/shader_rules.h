/* shader_rules.h - the D3D9 shader arithmetic rules (docs/shader-arithmetic.md), written once.
 *
 * Included by the VM's executor (shader_vm_exec.h) once per vector width: the includer defines
 * VM_VW (floats per vector) and the GCC/Clang vector types vf (float) and vi (int32) of that
 * width. Every function is a fixed sequence of IEEE operations per lane - comparisons and
 * bitwise selects, no libm, no FMA (the build has -ffp-contract=off) - so every width computes
 * the same bits. Denormals never reach these functions: values are flushed when they enter the
 * VM (rule_flush) and results are flushed by the FPU's FTZ/DAZ mode (shader_vm.c, R1).
 */
#ifndef D3D9EMU_SHADER_RULES_H
#define D3D9EMU_SHADER_RULES_H
#include <float.h>
#include <string.h>

#if defined(__SSE__)
#include <immintrin.h>
#endif

#define RULE static inline __attribute__((always_inline))

/* a lane-wise broadcast ((vf){0} + x would turn -0 into +0) */
RULE vf vsplat(float x)
{
    vf v = {0};
    for (int j = 0; j < VM_VW; j++) v[j] = x;
    return v;
}
RULE vi isplat(int32_t x) { return (vi){0} + x; }
/* m ? a : b for a mask m of -1 / 0 lanes */
RULE vf vsel(vi m, vf a, vf b) { return (vf)((m & (vi)a) | (~m & (vi)b)); }
RULE vi isel(vi m, vi a, vi b) { return (m & a) | (~m & b); }
RULE vf vabs(vf x) { return (vf)((vi)x & 0x7fffffff); }
RULE vf vneg(vf x) { return (vf)((vi)x ^ (int32_t)0x80000000); }

RULE vf vsqrt(vf x)
{
#if VM_VW == 16 && defined(__AVX512F__)
    return (vf)_mm512_sqrt_ps((__m512)x);
#elif VM_VW == 8 && defined(__AVX__)
    return (vf)_mm256_sqrt_ps((__m256)x);
#elif VM_VW == 4 && defined(__SSE__)
    return (vf)_mm_sqrt_ps((__m128)x);
#else
    vf r;
    for (int j = 0; j < VM_VW; j++) r[j] = __builtin_sqrtf(x[j]);   /* correctly rounded */
    return r;
#endif
}

/* R1: a value entering the VM - input, constant, literal - with a zero exponent becomes a
 * zero of its sign. */
RULE vf rule_flush(vf x)
{
    vi b = (vi)x;
    vi tiny = (b & 0x7f800000) == 0;
    return (vf)(b & ~(tiny & 0x007fffff));
}

/* R2: the legacy multiply: +0 when either operand is a zero (whatever the other one is). */
RULE vf rule_mul(vf a, vf b)
{
    vi z = (a == vsplat(0.0f)) | (b == vsplat(0.0f));
    return (vf)(~z & (vi)(a * b));
}

/* floor for every float: the integer part by truncation where |x| < 2^23 (above, x is an
 * integer, and NaN and inf stay themselves); floor(-0) = -0. */
RULE vf rule_floor(vf x)
{
    vi small = vabs(x) < vsplat(8388608.0f);
    vf xs = vsel(small, x, vsplat(0.0f));
    vf t = __builtin_convertvector(__builtin_convertvector(xs, vi), vf);
    t = t - vsel(t > xs, vsplat(1.0f), vsplat(0.0f));
    t = (vf)((vi)t | ((t == vsplat(0.0f)) & (vi)xs & (int32_t)0x80000000));
    return vsel(small, t, x);
}

/* R12 */
RULE vf rule_frc(vf x) { return x - rule_floor(x); }

/* R11: NaN -> 0 (the comparisons are false for NaN) */
RULE vf rule_sat(vf x)
{
    x = vsel(x > vsplat(0.0f), x, vsplat(0.0f));
    return vsel(x < vsplat(1.0f), x, vsplat(1.0f));
}

/* R9: operand order decides NaN */
RULE vf rule_max(vf a, vf b) { return vsel(a >= b, a, b); }
RULE vf rule_min(vf a, vf b) { return vsel(a < b, a, b); }

/* R10 */
RULE vf rule_slt(vf a, vf b) { return vsel(a < b, vsplat(1.0f), vsplat(0.0f)); }
RULE vf rule_sge(vf a, vf b) { return vsel(a >= b, vsplat(1.0f), vsplat(0.0f)); }
RULE vf rule_cmp(vf a, vf b, vf c) { return vsel(a >= vsplat(0.0f), b, c); }
RULE vf rule_cnd(vf a, vf b, vf c) { return vsel(a > vsplat(0.5f), b, c); }
RULE vf rule_sgn(vf x)
{
    return vsel(x > vsplat(0.0f), vsplat(1.0f), vsel(x < vsplat(0.0f), vsplat(-1.0f), vsplat(0.0f)));
}

/* R4: rcp(+-0) = +FLT_MAX */
RULE vf rule_rcp(vf x)
{
    return vsel(x == vsplat(0.0f), vsplat(FLT_MAX), vsplat(1.0f) / x);
}

/* R5: rsq(x) = 1 / sqrt(|x|), +FLT_MAX for 0 */
RULE vf rule_rsq(vf x)
{
    vf a = vabs(x);
    return vsel(a == vsplat(0.0f), vsplat(FLT_MAX), vsplat(1.0f) / vsqrt(a));
}

/* R6: 2^x = 2^n * p(f), n = floor(x), f = x - n in [0, 1); p a degree-6 fit of 2^f with
 * p(0) = 1 exactly, so integers are exact. Within 2 ulp (tests/vm). */
RULE vf rule_exp2(vf x)
{
    vf xc = vsel(x < vsplat(128.0f), x, vsplat(128.0f));        /* NaN -> 128, fixed below */
    xc = vsel(xc > vsplat(-127.0f), xc, vsplat(-127.0f));
    vf n = rule_floor(xc);
    vf f = xc - n;                                                 /* exact */
    vf p = vsplat(2.1612852287944406e-04f);
    p = p * f + vsplat(1.2467863271012902e-03f);
    p = p * f + vsplat(9.6754496917128563e-03f);
    p = p * f + vsplat(5.5485282093286514e-02f);
    p = p * f + vsplat(2.4022930860519409e-01f);
    p = p * f + vsplat(6.9314706325531006e-01f);
    p = vsplat(1.0f) + p * f;
    vi e = __builtin_convertvector(n, vi) + 127;                   /* in [0, 255] */
    e = isel(e > isplat(0), e, isplat(1));                         /* x < -126 is replaced below */
    e = isel(e < isplat(255), e, isplat(254));
    vf r = p * (vf)(e << 23);
    r = vsel(x >= vsplat(128.0f), vsplat(__builtin_inff()), r);
    r = vsel(x < vsplat(-126.0f), vsplat(0.0f), r);
    return vsel(x != x, x, r);
}

/* log2 of a finite positive normal x: x = m 2^e with m in [sqrt(1/2), sqrt(2)),
 * log2 m = t P(t^2), t = (m - 1) / (m + 1) (m - 1 exact). Exact at powers of two; within 3 ulp
 * (tests/vm). 0, inf and NaN give garbage here: the callers replace them. */
RULE vf log2_finite(vf x)
{
    vi b = (vi)x;
    vi e = ((b >> 23) & 0xff) - 127;
    vf m = (vf)((b & 0x007fffff) | 0x3f800000);
    vi big = m > vsplat(1.41421356f);
    m = vsel(big, m * vsplat(0.5f), m);
    e = e - big;                                                   /* big is -1 where true */
    vf t = (m - vsplat(1.0f)) / (m + vsplat(1.0f));
    vf s = t * t;
    vf p = vsplat(4.3174752593040466e-01f);
    p = p * s + vsplat(5.7671386003494263e-01f);
    p = p * s + vsplat(9.6179884672164917e-01f);
    p = p * s + vsplat(2.8853900432586670e+00f);
    return __builtin_convertvector(e, vf) + t * p;
}

/* R7: log2 |x|, -FLT_MAX for 0 */
RULE vf rule_log(vf x)
{
    vf a = vabs(x);
    vf r = log2_finite(a);
    r = vsel(a == vsplat(0.0f), vsplat(-FLT_MAX), r);
    r = vsel(a == vsplat(__builtin_inff()), a, r);
    return vsel(a != a, a, r);
}

/* R8: pow = exp2(y (x) log2 |x|), log2 0 = -inf inside pow */
RULE vf rule_pow(vf x, vf y)
{
    vf a = vabs(x);
    vf l = log2_finite(a);
    l = vsel(a == vsplat(0.0f), vsplat(-__builtin_inff()), l);
    l = vsel(a == vsplat(__builtin_inff()), a, l);
    l = vsel(a != a, a, l);
    return rule_exp2(rule_mul(y, l));
}

/* R13: the angle as f = x/(2 pi) - round(x/(2 pi)), then the octant g = f - q/4 (exact),
 * |g| <= 1/8, sin(2 pi g) and cos(2 pi g) by polynomials in g, rotated by the quadrant q. */
RULE void rule_sincos(vf x, vf *s, vf *c)
{
    const vf magic = vsplat(12582912.0f);                         /* 1.5 * 2^23: round to nearest */
    vi finite = vabs(x) < vsplat(__builtin_inff());
    vf u = vsel(finite, x, vsplat(0.0f)) * vsplat(0.15915494309189535f);
    vf ru = vsel(vabs(u) < vsplat(4194304.0f), (u + magic) - magic, u);
    vf f = u - ru;                                                 /* [-0.5, 0.5] */
    vf q = (f * vsplat(4.0f) + magic) - magic;                     /* -2 .. 2 */
    vf g = f - q * vsplat(0.25f);
    vf g2 = g * g;
    vf sp = vsplat(-7.539361572265625e+01f);
    sp = sp * g2 + vsplat(8.159235382080078e+01f);
    sp = sp * g2 + vsplat(-4.13416633605957e+01f);
    sp = sp * g2 + vsplat(6.2831854820251465e+00f);
    sp = sp * g;
    vf cp = vsplat(5.924597930908203e+01f);
    cp = cp * g2 + vsplat(-8.544374084472656e+01f);
    cp = cp * g2 + vsplat(6.493932342529297e+01f);
    cp = cp * g2 + vsplat(-1.9739208221435547e+01f);
    cp = vsplat(1.0f) + cp * g2;
    vi qi = __builtin_convertvector(q, vi) & 3;
    vi q1 = (qi & 1) != 0, q2 = (qi & 2) != 0;
    vf sv = vsel(q1, cp, sp), cv = vsel(q1, vneg(sp), cp);
    sv = vsel(q2, vneg(sv), sv);
    cv = vsel(q2, vneg(cv), cv);
    vf nan = vsplat(__builtin_nanf(""));
    *s = vsel(finite, sv, nan);
    *c = vsel(finite, cv, nan);
}

/* R14: nrm's scale: f = dp3 (legacy products), FLT_MAX for 0, else 1 / sqrt(f) */
RULE vf rule_nrm_factor(vf x, vf y, vf z)
{
    vf f = rule_mul(x, x) + rule_mul(y, y) + rule_mul(z, z);
    return vsel(f == vsplat(0.0f), vsplat(FLT_MAX), vsplat(1.0f) / vsqrt(f));
}

/* R15: lit's y and z */
RULE void rule_lit(vf x, vf y, vf w, vf *ly, vf *lz)
{
    const float maxpower = 127.9961f;
    vf p = vsel(w < vsplat(-maxpower), vsplat(-maxpower), w);     /* a NaN power stays NaN */
    p = vsel(p > vsplat(maxpower), vsplat(maxpower), p);
    vi xp = x > vsplat(0.0f);
    *ly = vsel(xp, x, vsplat(0.0f));
    *lz = vsel(xp & (y > vsplat(0.0f)), rule_pow(y, p), vsplat(0.0f));
}

/* R19: a0 from mova (round half away from zero, exact) or vs_1_1's mov (floor). A value that
 * is NaN, infinite or beyond 2^24 becomes an index no constant array has. */
#define RULE_A0_INVALID (-(1 << 30))
RULE vi rule_mova(vf x)
{
    vi ok = vabs(x) < vsplat(16777216.0f);
    vf xs = vsel(ok, x, vsplat(0.0f));
    vi t = __builtin_convertvector(xs, vi);                        /* truncation */
    vf r = xs - __builtin_convertvector(t, vf);                    /* exact, |r| < 1 */
    t = t - (r >= vsplat(0.5f)) + (r <= vsplat(-0.5f));
    return isel(ok, t, isplat(RULE_A0_INVALID));
}

RULE vi rule_mova_floor(vf x)
{
    vi ok = vabs(x) < vsplat(16777216.0f);
    vf xs = vsel(ok, x, vsplat(0.0f));
    vi t = __builtin_convertvector(xs, vi);
    t = t + (__builtin_convertvector(t, vf) > xs);                 /* -1 where truncation rounded up */
    return isel(ok, t, isplat(RULE_A0_INVALID));
}

#endif
