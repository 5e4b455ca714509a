/* fragment.c - per-fragment work: depth test, colour, alpha test, depth write, blend, write.
 *
 * Consumes: one row span [xl, xr] of a set-up triangle (setup.c), or single fragments from
 * lines.c. Produces: pixels in the colour and depth targets.
 * Two shapes of loop share one set of per-pixel formulas (pixel.h: row_setup, depth_at,
 * to_byte, output_pixel): the generic span works in batches of BATCH fragments, one stage at a
 * time (depth first, then colour only where the depth test passed, alpha test, depth write,
 * blend, write), and handles every state; the fast spans fuse the stages into one loop per
 * pixel for the common states (D24 depth test and write, no alpha test or blend, all
 * channels), with the state as compile-time constants so the loop vectorises - here in
 * portable C, in fragment_avx512.c with AVX-512 intrinsics. Each pixel's arithmetic is the
 * same in all of them, so forcing the generic path (D3D9EMU_OPT_FORCE_GENERIC) or the portable
 * loops (D3D9EMU_OPT_NO_SIMD) gives bit-identical frames. choose_span picks one per draw.
 */
#include "pixel.h"

/* Generic span: every state, in batches. */
void span_generic(struct raster *r, const struct tri *t, int y, int xl, int xr)
{
    const struct frag_state *fs = &r->d->fs;
    const struct d3d9emu_target *tg = &r->d->target;
    const int ztest = fs->ztest, zwrite = fs->zwrite, zfunc = fs->zfunc, dclass = fs->dclass;
    const int stencil = fs->stencil;
    const int phong = r->d->phong, flat = fs->flat;
    const int persp = t->persp;
    uint32_t *crow = (uint32_t *)(tg->color + (size_t)y * tg->color_pitch);
    uint8_t *drow = tg->depth ? tg->depth + (size_t)y * tg->depth_pitch : NULL;
    const double scale = fs->zscale;
    const int nc = phong ? r->d->nv : 4;
    struct row row;
    row_setup(t, xl, nc, &row);

    r->stats.generic_spans++;
    r->stats.fragments += (uint64_t)(xr - xl + 1);
    for (int xc = xl; xc <= xr; xc += BATCH) {
        const int n = xr - xc + 1 < BATCH ? xr - xc + 1 : BATCH;
        const int off = xc - xl + row.i0;        /* walk index of the batch's first pixel */
        uint8_t m[BATCH], zpass[BATCH];
        uint32_t zq[BATCH];
        float zf[BATCH];
        int any = 0;

        if (ztest) {
            if (dclass == DEPTH_32F) {
                const float *dp = (const float *)drow + xc;
                for (int i = 0; i < n; i++) {
                    zf[i] = (float)sat_d(row.zrow + row.dzdx * (double)(off + i));
                    m[i] = (uint8_t)compare_f(zfunc, zf[i], dp[i]);
                    any |= m[i];
                }
            } else {
                for (int i = 0; i < n; i++) zq[i] = depth_at(&row, off + i, scale);
                if (dclass == DEPTH_16) {
                    const uint16_t *dp = (const uint16_t *)drow + xc;
                    for (int i = 0; i < n; i++) m[i] = (uint8_t)compare(zfunc, zq[i], dp[i]);
                } else {
                    const uint32_t *dp = (const uint32_t *)drow + xc;
                    const int shift = dclass == DEPTH_24 ? 8 : 0;
                    for (int i = 0; i < n; i++) m[i] = (uint8_t)compare(zfunc, zq[i], dp[i] >> shift);
                }
                for (int i = 0; i < n; i++) any |= m[i];
            }
            if (stencil) {
                /* the stencil operations need every fragment the alpha test keeps */
                memcpy(zpass, m, (size_t)n);
                memset(m, 1, (size_t)n);
            } else if (!any) {
                continue;
            }
        } else {
            memset(m, 1, (size_t)n);
            if (stencil) memset(zpass, 1, (size_t)n);
        }

        /* colour from the varyings */
        float c[4][BATCH];
        if (phong) {
            for (int i = 0; i < n; i++) {
                if (!m[i]) continue;
                float w = persp ? 1.0f / (row.iw + row.diw * (float)(off + i)) : 1.0f;
                float p[MAXV], o[4];
                for (int j = 0; j < nc; j++) p[j] = (row.v[j] + row.dv[j] * (float)(off + i)) * w;
                phong_pixel(r->d, p, o);
                c[0][i] = o[0]; c[1][i] = o[1]; c[2][i] = o[2]; c[3][i] = o[3];
            }
        } else if (flat) {
            for (int j = 0; j < 4; j++)
                for (int i = 0; i < n; i++) c[j][i] = t->flat[j];
        } else if (persp) {
            float w[BATCH];
            for (int i = 0; i < n; i++) w[i] = 1.0f / (row.iw + row.diw * (float)(off + i));
            for (int j = 0; j < 4; j++)
                for (int i = 0; i < n; i++) c[j][i] = (row.v[j] + row.dv[j] * (float)(off + i)) * w[i];
        } else {
            for (int j = 0; j < 4; j++)
                for (int i = 0; i < n; i++) c[j][i] = madd(row.dv[j], (float)(off + i), row.v[j]);
        }

        if (fs->alphatest) {
            any = 0;
            for (int i = 0; i < n; i++) {
                m[i] &= (uint8_t)alpha_passes(fs, c[3][i]);
                any |= m[i];
            }
            if (!any) continue;
        }

        if (stencil) {
            stencil_batch(fs, t->ccw, (uint32_t *)drow + xc, n, m, zpass);
            any = 0;
            for (int i = 0; i < n; i++) any |= m[i];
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
        if (!fs->blend && fs->writemask == 0xf) {
            /* output_pixel without blend or mask, in a form that vectorises */
            const uint32_t amask = fs->dest_has_alpha ? 0u : 0xff000000u;
            for (int i = 0; i < n; i++) {
                uint32_t px = (to_byte(c[3][i]) << 24) | (to_byte(c[0][i]) << 16) |
                              (to_byte(c[1][i]) << 8) | to_byte(c[2][i]) | amask;
                cp[i] = m[i] ? px : cp[i];
            }
        } else {
            for (int i = 0; i < n; i++) {
                if (!m[i]) continue;
                float px[4] = {c[0][i], c[1][i], c[2][i], c[3][i]};
                cp[i] = output_pixel(fs, fs->blend, px, cp[i]);
            }
        }
    }
}

/* The fused loop in plain C: the portable twin of fast_loop_avx512, pixel by pixel. */
static ALWAYS_INLINE void fast_loop_scalar(const struct row *r, const struct tri *t, uint32_t *cp,
                                           uint32_t *dp, int n, uint32_t amask, const int ztest,
                                           const int zfunc, const int flat, const int persp)
{
    const int64_t dZ = r->dZ, zmax = r->zmax;
    const float *v = r->v, *d = r->dv, *f = t->flat;
    int64_t zacc = r->Zr + dZ * (int64_t)r->i0;
    for (int i = 0; i < n; i++, zacc += dZ) {
        int64_t z = zacc >> Z_FRAC;
        z = z > 0 ? z : 0;
        z = z < zmax ? z : zmax;
        const uint32_t zq = (uint32_t)z, old = ztest ? dp[i] : 0;
        const int pass = ztest ? compare(zfunc, zq, old >> 8) : 1;
        const float fi = (float)(r->i0 + i);
        const float w = persp ? 1.0f / (r->iw + r->diw * fi) : 1.0f;
        float c[4];
        for (int j = 0; j < 4; j++) {
            if (flat) c[j] = f[j];
            else if (persp) c[j] = (v[j] + d[j] * fi) * w;
            else c[j] = madd(d[j], fi, v[j]);
        }
        const uint32_t px = (to_byte(c[3]) << 24) | (to_byte(c[0]) << 16) | (to_byte(c[1]) << 8) |
                            to_byte(c[2]) | amask;
        cp[i] = pass ? px : cp[i];
        if (ztest) dp[i] = pass ? (zq << 8) | (old & 0xffu) : old;
    }
}

/* Fast span: no depth, or D24 depth test and write; no alpha test, no blend, all channels
 * written, colour from the varyings; ztest, zfunc and flat are compile-time constants. */
static ALWAYS_INLINE void span_fast(struct raster *r, const struct tri *t, int y, int xl, int xr,
                                    const int ztest, const int zfunc, const int flat)
{
    struct fast_span f;
    if (!fast_span_begin(r, t, y, xl, xr, ztest, flat, &f)) return;
    if (f.persp) fast_loop_scalar(&f.row, t, f.cp, f.dp, f.n, f.amask, ztest, zfunc, flat, 1);
    else fast_loop_scalar(&f.row, t, f.cp, f.dp, f.n, f.amask, ztest, zfunc, flat, 0);
}

#define SCALAR_VARIANT(zt, zf)                                                                        \
    static void span_fast_##zt##_##zf##_0(struct raster *r, const struct tri *t, int y, int xl, int xr) \
    {                                                                                                 \
        span_fast(r, t, y, xl, xr, zt, zf, 0);                                                        \
    }                                                                                                 \
    static void span_fast_##zt##_##zf##_1(struct raster *r, const struct tri *t, int y, int xl, int xr) \
    {                                                                                                 \
        span_fast(r, t, y, xl, xr, zt, zf, 1);                                                        \
    }
FAST_VARIANTS(SCALAR_VARIANT)
#define SCALAR_SPAN_ROW(zt, zf) {span_fast_##zt##_##zf##_0, span_fast_##zt##_##zf##_1},
static const span_fn fast_spans[FAST_ROWS][2] = {FAST_VARIANTS(SCALAR_SPAN_ROW)};

/* The span function (and the small-triangle path, or NULL) for a draw's states. */
span_fn choose_span(const struct draw_state *d, small_fn *small)
{
    const struct frag_state *fs = &d->fs;
    *small = NULL;
    if (d->ps_on) return span_shader;        /* pixel_shader.c */
    if (d->options & D3D9EMU_OPT_FORCE_GENERIC || d->phong) return span_generic;
    if (fs->alphatest || fs->blend || fs->writemask != 0xf || fs->stencil) return span_generic;
    if (d->target.color_format != D3DFMT_A8R8G8B8 && d->target.color_format != D3DFMT_X8R8G8B8)
        return span_generic;
    int z = 0;
    if (fs->ztest) {
        if (!fs->zwrite || fs->dclass != DEPTH_24 || fs->zfunc < D3DCMP_NEVER || fs->zfunc > D3DCMP_ALWAYS)
            return span_generic;
        z = fs->zfunc;
    }
    const int flat = fs->flat != 0;
#if HAVE_AVX512
    if (!(d->options & D3D9EMU_OPT_NO_SIMD)) {
        *small = small_tris_avx512[z][flat];
        return fast_spans_avx512[z][flat];
    }
#endif
    return fast_spans[z][flat];
}

/* One fragment with its final varyings (lines and points): the same stages and arithmetic. */
void fragment_single(struct raster *r, int x, int y, double z, const float *var)
{
    const struct frag_state *fs = &r->d->fs;
    const struct d3d9emu_target *tg = &r->d->target;
    if (x < r->d->rx0 || x >= r->d->rx1 || y < r->d->ry0 || y >= r->d->ry1) return;
    if (!owns_row(r, y)) return;
    r->stats.fragments++;
    if (r->d->ps_on) {
        shader_fragment(r, x, y, z, var);     /* pixel_shader.c */
        return;
    }
    uint8_t *drow = tg->depth ? tg->depth + (size_t)y * tg->depth_pitch : NULL;
    uint32_t zq = 0;
    float zf = 0.0f;
    uint8_t zpass = 1;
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
        if (!pass && !fs->stencil) return;
        zpass = (uint8_t)pass;
    }
    float c[4] = {var[0], var[1], var[2], var[3]};
    if (r->d->phong) phong_pixel(r->d, var, c);
    if (fs->alphatest && !alpha_passes(fs, c[3])) return;
    if (fs->stencil) {
        uint8_t m = 1;       /* lines and points are clockwise */
        stencil_batch(fs, 0, (uint32_t *)drow + x, 1, &m, &zpass);
        if (!m) return;
    }
    if (fs->zwrite) {
        if (fs->dclass == DEPTH_16) ((uint16_t *)drow)[x] = (uint16_t)zq;
        else if (fs->dclass == DEPTH_24) ((uint32_t *)drow)[x] = (zq << 8) | (((uint32_t *)drow)[x] & 0xffu);
        else if (fs->dclass == DEPTH_32) ((uint32_t *)drow)[x] = zq;
        else ((float *)drow)[x] = zf;
    }
    uint32_t *cp = (uint32_t *)(tg->color + (size_t)y * tg->color_pitch) + x;
    *cp = output_pixel(fs, fs->blend, c, *cp);
}
