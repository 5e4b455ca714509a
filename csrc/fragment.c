/* fragment.c - per-fragment work: depth test, colour, alpha test, depth write, blend, write.
 *
 * Consumes: one row span [xl, xr] of a set-up triangle (setup.c), or single fragments from
 * lines.c. Produces: pixels in the colour and depth targets.
 * A span is processed in batches of BATCH fragments, one stage at a time over the batch, so
 * the loops vectorise: depth (early, before any colour work), colour from the varyings,
 * alpha test, depth write, blend and colour write. span_impl is written once; the generic span
 * calls it with the draw's state read at run time, each fast path with some of that state as
 * compile-time constants. The arithmetic is the same, so forcing the generic path
 * (D3D9EMU_OPT_FORCE_GENERIC) gives bit-identical frames.
 */
#include "internal.h"

#define ALWAYS_INLINE inline __attribute__((always_inline))

static ALWAYS_INLINE int compare(int func, uint32_t a, uint32_t b)
{
    switch (func) {
    case D3DCMP_NEVER: return 0;
    case D3DCMP_LESS: return a < b;
    case D3DCMP_EQUAL: return a == b;
    case D3DCMP_LESSEQUAL: return a <= b;
    case D3DCMP_GREATER: return a > b;
    case D3DCMP_NOTEQUAL: return a != b;
    case D3DCMP_GREATEREQUAL: return a >= b;
    default: return 1;
    }
}

static ALWAYS_INLINE int compare_f(int func, float a, float b)
{
    switch (func) {
    case D3DCMP_NEVER: return 0;
    case D3DCMP_LESS: return a < b;
    case D3DCMP_EQUAL: return a == b;
    case D3DCMP_LESSEQUAL: return a <= b;
    case D3DCMP_GREATER: return a > b;
    case D3DCMP_NOTEQUAL: return a != b;
    case D3DCMP_GREATEREQUAL: return a >= b;
    default: return 1;
    }
}

/* Unorm depth d = round(z (2^n - 1)) of the clamped z (spec digest §5.3). */
static ALWAYS_INLINE uint32_t quantize_depth(double z, double scale)
{
    return (uint32_t)(sat_d(z) * scale + 0.5);
}

static ALWAYS_INLINE uint32_t to_unorm8(float c)
{
    return (uint32_t)(sat(c) * 255.0f + 0.5f);
}

/* Blend factor f for the four channels (spec digest §2.6). */
static ALWAYS_INLINE void blend_factor(int f, const float s[4], const float d[4], const float bf[4],
                                       float out[4])
{
    switch (f) {
    case D3DBLEND_ZERO: out[0] = out[1] = out[2] = out[3] = 0.0f; break;
    case D3DBLEND_SRCCOLOR: for (int i = 0; i < 4; i++) out[i] = s[i]; break;
    case D3DBLEND_INVSRCCOLOR: for (int i = 0; i < 4; i++) out[i] = 1.0f - s[i]; break;
    case D3DBLEND_SRCALPHA: out[0] = out[1] = out[2] = out[3] = s[3]; break;
    case D3DBLEND_INVSRCALPHA: out[0] = out[1] = out[2] = out[3] = 1.0f - s[3]; break;
    case D3DBLEND_DESTALPHA: out[0] = out[1] = out[2] = out[3] = d[3]; break;
    case D3DBLEND_INVDESTALPHA: out[0] = out[1] = out[2] = out[3] = 1.0f - d[3]; break;
    case D3DBLEND_DESTCOLOR: for (int i = 0; i < 4; i++) out[i] = d[i]; break;
    case D3DBLEND_INVDESTCOLOR: for (int i = 0; i < 4; i++) out[i] = 1.0f - d[i]; break;
    case D3DBLEND_SRCALPHASAT: {
        float x = fminf(s[3], 1.0f - d[3]);
        out[0] = out[1] = out[2] = x;
        out[3] = 1.0f;
        break;
    }
    case D3DBLEND_BLENDFACTOR: for (int i = 0; i < 4; i++) out[i] = bf[i]; break;
    case D3DBLEND_INVBLENDFACTOR: for (int i = 0; i < 4; i++) out[i] = 1.0f - bf[i]; break;
    default: out[0] = out[1] = out[2] = out[3] = 1.0f; break;   /* ONE, and no dual source */
    }
}

static ALWAYS_INLINE float blend_op(int op, float s, float fs, float d, float fd)
{
    switch (op) {
    case D3DBLENDOP_SUBTRACT: return s * fs - d * fd;
    case D3DBLENDOP_REVSUBTRACT: return d * fd - s * fs;
    case D3DBLENDOP_MIN: return fminf(s, d);
    case D3DBLENDOP_MAX: return fmaxf(s, d);
    default: return s * fs + d * fd;
    }
}

static ALWAYS_INLINE uint32_t unpack_channel(uint32_t p, int shift) { return (p >> shift) & 0xff; }

/* The new value of one destination pixel for the source colour c (rgba in [0, 1]). */
static ALWAYS_INLINE uint32_t output_pixel(const struct frag_state *fs, int blend, const float c[4],
                                           uint32_t old)
{
    float o[4];
    if (blend) {
        const float src[4] = {sat(c[0]), sat(c[1]), sat(c[2]), sat(c[3])};
        float dst[4] = {unpack_channel(old, 16) / 255.0f, unpack_channel(old, 8) / 255.0f,
                        unpack_channel(old, 0) / 255.0f,
                        fs->dest_has_alpha ? unpack_channel(old, 24) / 255.0f : 1.0f};
        float f_s[4], f_d[4], fa_s[4], fa_d[4];
        blend_factor(fs->srcblend, src, dst, fs->blendfactor, f_s);
        blend_factor(fs->destblend, src, dst, fs->blendfactor, f_d);
        blend_factor(fs->srcblend_a, src, dst, fs->blendfactor, fa_s);
        blend_factor(fs->destblend_a, src, dst, fs->blendfactor, fa_d);
        for (int i = 0; i < 3; i++) o[i] = blend_op(fs->blendop, src[i], f_s[i], dst[i], f_d[i]);
        o[3] = blend_op(fs->blendop_a, src[3], fa_s[3], dst[3], fa_d[3]);
    } else {
        o[0] = c[0]; o[1] = c[1]; o[2] = c[2]; o[3] = c[3];
    }
    uint32_t a = fs->dest_has_alpha ? to_unorm8(o[3]) : 0xffu;
    uint32_t p = (a << 24) | (to_unorm8(o[0]) << 16) | (to_unorm8(o[1]) << 8) | to_unorm8(o[2]);
    return (p & ~fs->keep_mask) | (old & fs->keep_mask);
}

static ALWAYS_INLINE int alpha_passes(const struct frag_state *fs, float a)
{
    /* DXVK compares round-to-even(alpha * 255) with ALPHAREF (spec digest §2.5). */
    int a8 = (int)rintf(sat(a) * 255.0f);
    return compare(fs->alphafunc, (uint32_t)a8, (uint32_t)fs->alpharef);
}

static ALWAYS_INLINE void span_impl(struct context *ctx, const struct tri *t, int y, int xl, int xr,
                                    const int ztest, const int zwrite, const int zfunc,
                                    const int dclass, const int flat, const int spec,
                                    const int alphatest, const int blend, const int plain_write,
                                    const int phong)
{
    const struct frag_state *fs = &ctx->d.fs;
    const struct d3d9emu_target *tg = &ctx->state.target;
    uint32_t *crow = (uint32_t *)(tg->color + (size_t)y * tg->color_pitch);
    uint8_t *drow = tg->depth ? tg->depth + (size_t)y * tg->depth_pitch : NULL;
    const double scale = fs->zscale;
    const double dzdx = t->dzdx;
    const double zrow = t->z0 + dzdx * ((double)xl - t->ox) + t->dzdy * ((double)y - t->oy);
    const int persp = t->persp;
    const double rx = (double)xl - t->ox, ry = (double)y - t->oy;
    const float iwrow = (float)((double)t->iw0 + (double)t->diwdx * rx + (double)t->diwdy * ry);
    const float diw = t->diwdx;
    const int nc = phong ? ctx->d.nv : (spec ? 8 : 4);
    float vrow[MAXV], dv[MAXV];
    for (int j = 0; j < nc; j++) {
        vrow[j] = (float)((double)t->a0[j] + (double)t->dadx[j] * rx + (double)t->dady[j] * ry);
        dv[j] = t->dadx[j];
    }

    ctx->stats.fragments += (uint64_t)(xr - xl + 1);
    for (int xc = xl; xc <= xr; xc += BATCH) {
        const int n = xr - xc + 1 < BATCH ? xr - xc + 1 : BATCH;
        const int off = xc - xl;
        uint8_t m[BATCH];
        uint32_t zq[BATCH];
        float zf[BATCH];
        int any = 0;

        if (ztest) {
            if (dclass == DEPTH_16) {
                const uint16_t *dp = (const uint16_t *)drow + xc;
                for (int i = 0; i < n; i++) {
                    zq[i] = quantize_depth(zrow + dzdx * (double)(off + i), scale);
                    m[i] = (uint8_t)compare(zfunc, zq[i], dp[i]);
                    any |= m[i];
                }
            } else if (dclass == DEPTH_24) {
                const uint32_t *dp = (const uint32_t *)drow + xc;
                for (int i = 0; i < n; i++) {
                    zq[i] = quantize_depth(zrow + dzdx * (double)(off + i), scale);
                    m[i] = (uint8_t)compare(zfunc, zq[i], dp[i] >> 8);
                    any |= m[i];
                }
            } else if (dclass == DEPTH_32) {
                const uint32_t *dp = (const uint32_t *)drow + xc;
                for (int i = 0; i < n; i++) {
                    zq[i] = quantize_depth(zrow + dzdx * (double)(off + i), scale);
                    m[i] = (uint8_t)compare(zfunc, zq[i], dp[i]);
                    any |= m[i];
                }
            } else {
                const float *dp = (const float *)drow + xc;
                for (int i = 0; i < n; i++) {
                    double z = sat_d(zrow + dzdx * (double)(off + i));
                    zf[i] = (float)z;
                    m[i] = (uint8_t)compare_f(zfunc, zf[i], dp[i]);
                    any |= m[i];
                }
            }
            if (!any) continue;
        } else {
            memset(m, 1, (size_t)n);
        }

        /* colour from the varyings */
        float c[4][BATCH];
        float sp[3][BATCH];
        if (phong) {
            for (int i = 0; i < n; i++) {
                if (!m[i]) continue;
                float w = persp ? 1.0f / (iwrow + diw * (float)(off + i)) : 1.0f;
                float p[MAXV], o[4];
                for (int j = 0; j < nc; j++) p[j] = (vrow[j] + dv[j] * (float)(off + i)) * w;
                phong_pixel(&ctx->d, p, o);
                c[0][i] = o[0]; c[1][i] = o[1]; c[2][i] = o[2]; c[3][i] = o[3];
            }
        } else if (flat) {
            for (int j = 0; j < 4; j++)
                for (int i = 0; i < n; i++) c[j][i] = t->flat[j];
            if (spec)
                for (int j = 0; j < 3; j++)
                    for (int i = 0; i < n; i++) sp[j][i] = t->flat[4 + j];
        } else if (persp) {
            float w[BATCH];
            for (int i = 0; i < n; i++) w[i] = 1.0f / (iwrow + diw * (float)(off + i));
            for (int j = 0; j < 4; j++)
                for (int i = 0; i < n; i++) c[j][i] = (vrow[j] + dv[j] * (float)(off + i)) * w[i];
            if (spec)
                for (int j = 0; j < 3; j++)
                    for (int i = 0; i < n; i++)
                        sp[j][i] = (vrow[4 + j] + dv[4 + j] * (float)(off + i)) * w[i];
        } else {
            for (int j = 0; j < 4; j++)
                for (int i = 0; i < n; i++) c[j][i] = vrow[j] + dv[j] * (float)(off + i);
            if (spec)
                for (int j = 0; j < 3; j++)
                    for (int i = 0; i < n; i++) sp[j][i] = vrow[4 + j] + dv[4 + j] * (float)(off + i);
        }
        if (spec)
            for (int j = 0; j < 3; j++)
                for (int i = 0; i < n; i++) c[j][i] += sp[j][i];

        if (alphatest) {
            any = 0;
            for (int i = 0; i < n; i++) {
                m[i] &= (uint8_t)alpha_passes(fs, c[3][i]);
                any |= m[i];
            }
            if (!any) continue;
        }

        if (zwrite) {
            if (dclass == DEPTH_16) {
                uint16_t *dp = (uint16_t *)drow + xc;
                for (int i = 0; i < n; i++)
                    if (m[i]) dp[i] = (uint16_t)zq[i];
            } else if (dclass == DEPTH_24) {
                uint32_t *dp = (uint32_t *)drow + xc;
                for (int i = 0; i < n; i++)
                    if (m[i]) dp[i] = (zq[i] << 8) | (dp[i] & 0xffu);
            } else if (dclass == DEPTH_32) {
                uint32_t *dp = (uint32_t *)drow + xc;
                for (int i = 0; i < n; i++)
                    if (m[i]) dp[i] = zq[i];
            } else {
                float *dp = (float *)drow + xc;
                for (int i = 0; i < n; i++)
                    if (m[i]) dp[i] = zf[i];
            }
        }

        uint32_t *cp = crow + xc;
        if (plain_write) {
            /* no blend, all channels written, A8R8G8B8 or X8R8G8B8 */
            const uint32_t amask = fs->dest_has_alpha ? 0u : 0xff000000u;
            for (int i = 0; i < n; i++) {
                uint32_t p = (to_unorm8(c[3][i]) << 24) | (to_unorm8(c[0][i]) << 16) |
                             (to_unorm8(c[1][i]) << 8) | to_unorm8(c[2][i]);
                if (m[i]) cp[i] = p | amask;
            }
        } else {
            for (int i = 0; i < n; i++) {
                if (!m[i]) continue;
                float px[4] = {c[0][i], c[1][i], c[2][i], c[3][i]};
                cp[i] = output_pixel(fs, blend, px, cp[i]);
            }
        }
    }
}

static void span_generic(struct context *ctx, const struct tri *t, int y, int xl, int xr)
{
    const struct frag_state *fs = &ctx->d.fs;
    ctx->stats.generic_spans++;
    const int phong = ctx->d.phong;
    span_impl(ctx, t, y, xl, xr, fs->ztest, fs->zwrite, fs->zfunc, fs->dclass, fs->flat,
              fs->specular && !phong, fs->alphatest, fs->blend, 0, phong);
}

/* Fast paths: the textbook states (depth LESSEQUAL or LESS on D24, write on, no alpha test,
 * no blend, all channels written), Gouraud or flat, with or without specular. */
#define FAST_SPAN(name, zfunc, flat, spec)                                              \
    static void name(struct context *ctx, const struct tri *t, int y, int xl, int xr)   \
    {                                                                                  \
        ctx->stats.fast_spans++;                                                       \
        span_impl(ctx, t, y, xl, xr, 1, 1, zfunc, DEPTH_24, flat, spec, 0, 0, 1, 0);   \
    }
FAST_SPAN(span_le_gouraud, D3DCMP_LESSEQUAL, 0, 0)
FAST_SPAN(span_le_gouraud_spec, D3DCMP_LESSEQUAL, 0, 1)
FAST_SPAN(span_le_flat, D3DCMP_LESSEQUAL, 1, 0)
FAST_SPAN(span_less_gouraud, D3DCMP_LESS, 0, 0)
FAST_SPAN(span_less_gouraud_spec, D3DCMP_LESS, 0, 1)

static void span_nodepth_gouraud(struct context *ctx, const struct tri *t, int y, int xl, int xr)
{
    ctx->stats.fast_spans++;
    span_impl(ctx, t, y, xl, xr, 0, 0, D3DCMP_ALWAYS, DEPTH_NONE, 0, 0, 0, 0, 1, 0);
}

span_fn choose_span(struct context *ctx)
{
    const struct frag_state *fs = &ctx->d.fs;
    if (ctx->state.options & D3D9EMU_OPT_FORCE_GENERIC || ctx->d.phong) return span_generic;
    if (fs->alphatest || fs->blend || fs->writemask != 0xf) return span_generic;
    if (!fs->ztest) return (!fs->flat && !fs->specular) ? span_nodepth_gouraud : span_generic;
    if (!fs->zwrite || fs->dclass != DEPTH_24) return span_generic;
    if (fs->zfunc == D3DCMP_LESSEQUAL) {
        if (fs->flat) return fs->specular ? span_generic : span_le_flat;
        return fs->specular ? span_le_gouraud_spec : span_le_gouraud;
    }
    if (fs->zfunc == D3DCMP_LESS && !fs->flat)
        return fs->specular ? span_less_gouraud_spec : span_less_gouraud;
    return span_generic;
}

/* One fragment with its final varyings (lines and points): the same stages and arithmetic. */
void fragment_single(struct context *ctx, int x, int y, double z, float rhw, const float *var)
{
    const struct frag_state *fs = &ctx->d.fs;
    const struct d3d9emu_target *tg = &ctx->state.target;
    (void)rhw;
    if (x < ctx->d.rx0 || x >= ctx->d.rx1 || y < ctx->d.ry0 || y >= ctx->d.ry1) return;
    ctx->stats.fragments++;
    uint8_t *drow = tg->depth ? tg->depth + (size_t)y * tg->depth_pitch : NULL;
    uint32_t zq = 0;
    float zf = 0.0f;
    if (fs->ztest) {
        int pass;
        if (fs->dclass == DEPTH_32F) {
            zf = (float)sat_d(z);
            pass = compare_f(fs->zfunc, zf, ((float *)drow)[x]);
        } else {
            zq = quantize_depth(z, fs->zscale);
            uint32_t stored = fs->dclass == DEPTH_16 ? ((uint16_t *)drow)[x]
                            : fs->dclass == DEPTH_24 ? ((uint32_t *)drow)[x] >> 8
                                                     : ((uint32_t *)drow)[x];
            pass = compare(fs->zfunc, zq, stored);
        }
        if (!pass) return;
    }
    float c[4] = {var[0], var[1], var[2], var[3]};
    if (ctx->d.phong)
        phong_pixel(&ctx->d, var, c);
    else if (fs->specular)
        for (int j = 0; j < 3; j++) c[j] += var[4 + j];
    if (fs->alphatest && !alpha_passes(fs, c[3])) return;
    if (fs->zwrite) {
        if (fs->dclass == DEPTH_16) ((uint16_t *)drow)[x] = (uint16_t)zq;
        else if (fs->dclass == DEPTH_24) ((uint32_t *)drow)[x] = (zq << 8) | (((uint32_t *)drow)[x] & 0xffu);
        else if (fs->dclass == DEPTH_32) ((uint32_t *)drow)[x] = zq;
        else ((float *)drow)[x] = zf;
    }
    uint32_t *cp = (uint32_t *)(tg->color + (size_t)y * tg->color_pitch) + x;
    *cp = output_pixel(fs, fs->blend, c, *cp);
}
