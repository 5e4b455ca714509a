/* pixel_shader.c - the pixel shader stage.
 *
 * Consumes: row spans of set-up triangles (setup.c calls span_shader, chosen by choose_span
 * when a pixel shader runs) and single fragments of lines and points (fragment_single).
 * Produces: pixels, through the formulas of pixel.h (depth, alpha test, blend, write).
 * The depth test runs first (early depth) unless the shader writes oDepth; the fragments that
 * pass are gathered into full blocks of 16 - across rows, triangles and primitives - with the
 * pixel shader's inputs interpolated straight into the lanes of the VM's input registers (only
 * what the shader reads, with the span code's arithmetic, so a varying comes out as the
 * fixed-function spans would give it). A full block runs the program (shader_vm_exec.h), then
 * each lane that was not killed (texkill) takes the late depth test (oDepth), the alpha test,
 * the depth write, blending and the write. Gathering across primitives keeps primitive order
 * per pixel: a fragment whose pixel is already waiting in the block first runs the block
 * (ps_block holds distinct pixels), so every fragment tests and writes the target as the ones
 * before it left it - the frames of drawing fragment by fragment. Each walk over a draw's
 * primitives ends with shader_flush (raster_end).
 */
#include "pixel.h"

#define LANES D3D9EMU_VM_LANES

static inline float flush_denormal(float x)      /* R1, as vertex_shader.c */
{
    uint32_t b;
    memcpy(&b, &x, 4);
    b &= 0x80000000u | (0u - (uint32_t)((b & 0x7f800000u) != 0));
    memcpy(&x, &b, 4);
    return x;
}

static inline void block_clear(struct ps_block *b)
{
    b->n = 0;
    memset(b->y, 0xff, sizeof(b->y));      /* -1: no pixel */
    b->x0 = b->y0 = 1;
    b->x1 = b->y1 = 0;
}

/* A thread binds to a draw: the prologue's values into its register files. */
void shader_bind(struct raster *r)
{
    const struct draw_state *d = r->d;
    const struct stage_draw *st[2] = {d->vs_on ? &d->vs : NULL, d->ps_on ? &d->ps : NULL};
    float *files[2] = {r->vsregs, r->psregs};
    for (int s = 0; s < 2; s++) {
        if (!st[s]) continue;
        for (uint32_t k = 0; k < st[s]->npro; k++) {
            float *dst = files[s] + (size_t)st[s]->pro_reg[k] * LANES;
            const float v = st[s]->pro_val[k];
            for (int l = 0; l < LANES; l++) dst[l] = v;
        }
    }
    block_clear(&r->blk);
}

/* Run the block and write its fragments. */
void shader_flush(struct raster *r)
{
    struct ps_block *b = &r->blk;
    const int n = b->n;
    if (!n) return;
    const struct draw_state *d = r->d;
    const struct frag_state *fs = &d->fs;
    const struct d3d9emu_target *tg = &d->target;
    const struct d3d9emu_link *L = &d->link;
    float *regs = r->psregs;
    uint32_t killed = 0, saved = vm_fp_enter();
    d->ps.exec(d->ps.vm, &d->ps.u, regs, d->ps.vm->body, (1u << n) - 1, &killed);
    vm_fp_leave(saved);
    r->stats.shaded_fragments += (uint64_t)n;
    r->stats.shader_blocks++;
    static const float zero[LANES];
    const float *c[4];
    for (int j = 0; j < 4; j++) c[j] = L->color[j] >= 0 ? regs + (size_t)L->color[j] * LANES : zero;
    const float *oz = L->depth >= 0 ? regs + (size_t)L->depth * LANES : NULL;
    /* without blending, every lane's new pixel at once (a loop that vectorises); the kept
     * channels (COLORWRITEENABLE) come from the target as each lane is written */
    const int blend = fs->blend;
    const uint32_t keep = fs->keep_mask;
    uint32_t packed[LANES];
    if (!blend)
        for (int l = 0; l < LANES; l++) {
            const float px[4] = {c[0][l], c[1][l], c[2][l], c[3][l]};
            packed[l] = output_pixel(fs, 0, px, 0);
        }
    for (int l = 0; l < n; l++) {
        if ((killed >> l) & 1) continue;        /* texkill: nothing written, depth neither (R24) */
        const int x = b->x[l], y = b->y[l];
        uint8_t *drow = tg->depth ? tg->depth + (size_t)y * tg->depth_pitch : NULL;
        uint32_t zq = b->zq[l];
        float zf = b->zf[l];
        uint8_t zpass = 1;
        if (fs->ztest && (oz || fs->stencil)) {
            /* the depth test after the shader: on oDepth, or with the stencil on (its
             * operations need the alpha test's and the depth test's results together) */
            int pass;
            if (fs->dclass == DEPTH_32F) {
                if (oz) zf = (float)sat_d((double)oz[l]);
                pass = compare_f(fs->zfunc, zf, ((float *)drow)[x]);
            } else {
                if (oz) zq = quantize_depth((double)oz[l], fs->zscale);
                uint32_t stored = fs->dclass == DEPTH_16 ? ((uint16_t *)drow)[x]
                                : fs->dclass == DEPTH_24 ? ((uint32_t *)drow)[x] >> 8
                                                         : ((uint32_t *)drow)[x];
                pass = compare(fs->zfunc, zq, stored);
            }
            if (!pass && !fs->stencil) continue;
            zpass = (uint8_t)pass;
        }
        float px[4] = {c[0][l], c[1][l], c[2][l], c[3][l]};
        if (fs->alphatest && !alpha_passes(fs, px[3])) continue;
        if (fs->stencil) {
            uint8_t keep = 1;
            stencil_batch(fs, b->ccw[l], (uint32_t *)drow + x, 1, &keep, &zpass);   /* stencil.c */
            if (!keep) continue;
        }
        if (fs->zwrite) {
            if (fs->dclass == DEPTH_16) ((uint16_t *)drow)[x] = (uint16_t)zq;
            else if (fs->dclass == DEPTH_24) ((uint32_t *)drow)[x] = (zq << 8) | (((uint32_t *)drow)[x] & 0xffu);
            else if (fs->dclass == DEPTH_32) ((uint32_t *)drow)[x] = zq;
            else ((float *)drow)[x] = zf;
        }
        uint32_t *cp = (uint32_t *)(tg->color + (size_t)y * tg->color_pitch) + x;
        if (blend) *cp = output_pixel(fs, 1, px, *cp);
        else if (keep) *cp = packed[l] | (*cp & keep);
        else *cp = packed[l];                   /* no read: every channel written */
    }
    block_clear(b);
}

/* ok[i] = compare(func, a[i], b[i]) for i < n, the function chosen once (each loop vectorises). */
#define DEPTH_PASS(name, T)                                                                 \
    static void name(int func, const T *a, const T *b, int n, uint8_t *ok)                  \
    {                                                                                       \
        switch (func) {                                                                     \
        case D3DCMP_LESS: for (int i = 0; i < n; i++) ok[i] = a[i] < b[i]; break;           \
        case D3DCMP_LESSEQUAL: for (int i = 0; i < n; i++) ok[i] = a[i] <= b[i]; break;     \
        case D3DCMP_GREATER: for (int i = 0; i < n; i++) ok[i] = a[i] > b[i]; break;        \
        case D3DCMP_GREATEREQUAL: for (int i = 0; i < n; i++) ok[i] = a[i] >= b[i]; break;  \
        case D3DCMP_EQUAL: for (int i = 0; i < n; i++) ok[i] = a[i] == b[i]; break;         \
        case D3DCMP_NOTEQUAL: for (int i = 0; i < n; i++) ok[i] = a[i] != b[i]; break;      \
        default: for (int i = 0; i < n; i++) ok[i] = (uint8_t)compare(func, 0, 0); break;   \
        }                                                                                   \
    }
DEPTH_PASS(depth_pass, uint32_t)
DEPTH_PASS(depth_pass_f, float)

/* Whether a fragment waiting in the block lies on row y between xl and xr. */
static inline int waiting(const struct ps_block *b, int y, int xl, int xr)
{
    int hit = 0;
    for (int l = 0; l < LANES; l++) hit |= (b->y[l] == y) & (b->x[l] >= xl) & (b->x[l] <= xr);
    return hit;
}

/* The inputs of lane l from the final varyings var (lines and points). */
static void fill_lane(struct raster *r, int l, int x, int y, float face, const float *var)
{
    const struct d3d9emu_link *L = &r->d->link;
    float *regs = r->psregs;
    for (uint32_t k = 0; k < L->npin; k++) {
        const struct d3d9emu_psrc *p = &L->pin[k];
        float v;
        switch (p->kind) {
        case D3D9EMU_PIN_VARYING: v = p->sat ? sat(var[p->index]) : var[p->index]; break;
        case D3D9EMU_PIN_POS_X: v = (float)x; break;
        case D3D9EMU_PIN_POS_Y: v = (float)y; break;
        case D3D9EMU_PIN_FACE: v = face; break;
        default: v = p->value; break;
        }
        regs[(size_t)p->reg * LANES + l] = flush_denormal(v);
    }
}

void span_shader(struct raster *r, const struct tri *t, int y, int xl, int xr)
{
    const struct draw_state *d = r->d;
    const struct frag_state *fs = &d->fs;
    const struct d3d9emu_target *tg = &d->target;
    const struct d3d9emu_link *L = &d->link;
    struct ps_block *b = &r->blk;
    /* early depth, unless the shader writes oDepth or the stencil needs the late order */
    const int early = fs->ztest && L->depth < 0 && !fs->stencil, dclass = fs->dclass, zfunc = fs->zfunc;
    const int persp = t->persp;
    const uint64_t flat = fs->flat ? d->flat_mask : 0;
    uint8_t *drow = tg->depth ? tg->depth + (size_t)y * tg->depth_pitch : NULL;
    const double scale = fs->zscale;
    float *regs = r->psregs;
    struct row row;
    if (t->seq != b->seq) {
        /* a new triangle: the box of what earlier primitives left in the block */
        b->seq = t->seq;
        b->x0 = b->y0 = INT32_MAX;
        b->x1 = b->y1 = INT32_MIN;
        for (int l = 0; l < b->n; l++) {
            b->x0 = b->x[l] < b->x0 ? b->x[l] : b->x0;
            b->x1 = b->x[l] > b->x1 ? b->x[l] : b->x1;
            b->y0 = b->y[l] < b->y0 ? b->y[l] : b->y0;
            b->y1 = b->y[l] > b->y1 ? b->y[l] : b->y1;
        }
    }
    /* a triangle covers a pixel once: only earlier primitives' fragments can be on this span */
    if (b->n && y >= b->y0 && y <= b->y1 && xr >= b->x0 && xl <= b->x1 && waiting(b, y, xl, xr))
        shader_flush(r);
    row_setup(t, xl, d->nv, &row);
    r->stats.generic_spans++;
    r->stats.fragments += (uint64_t)(xr - xl + 1);
    for (int xc = xl; xc <= xr; xc += BATCH) {
        const int n = xr - xc + 1 < BATCH ? xr - xc + 1 : BATCH;
        const int off = xc - xl + row.i0;        /* walk index of the batch's first pixel */
        uint32_t zq[BATCH];
        float zf[BATCH];
        uint8_t idx[BATCH];
        int m = 0;
        if (early) {
            uint8_t ok[BATCH];
            if (dclass == DEPTH_32F) {
                const float *dp = (const float *)drow + xc;
                for (int i = 0; i < n; i++) zf[i] = (float)sat_d(row.zrow + row.dzdx * (double)(off + i));
                depth_pass_f(zfunc, zf, dp, n, ok);
            } else {
                uint32_t stored[BATCH];
                if (row.zint) {          /* the exact fixed-point walk (depth_at), groups of 8 */
                    const int nn = (n + 7) & ~7;
                    for (int i0 = 0; i0 < nn; i0 += 8)
                        for (int i = i0; i < i0 + 8; i++) {
                            /* unsigned: lanes past n may leave the range the walk is exact in */
                            int64_t z = (int64_t)((uint64_t)row.Zr + (uint64_t)row.dZ * (uint64_t)(int64_t)(off + i)) >> Z_FRAC;
                            z = z > 0 ? z : 0;
                            zq[i] = (uint32_t)(z < row.zmax ? z : row.zmax);
                        }
                } else {
                    for (int i = 0; i < n; i++) zq[i] = depth_at(&row, off + i, scale);
                }
                if (dclass == DEPTH_16) {
                    const uint16_t *dp = (const uint16_t *)drow + xc;
                    for (int i = 0; i < n; i++) stored[i] = dp[i];
                } else {
                    const uint32_t *dp = (const uint32_t *)drow + xc;
                    const int shift = dclass == DEPTH_24 ? 8 : 0;
                    for (int i = 0; i < n; i++) stored[i] = dp[i] >> shift;
                }
                depth_pass(zfunc, zq, stored, n, ok);
            }
            for (int i = 0; i < n; i++) {
                idx[m] = (uint8_t)i;
                m += ok[i];
            }
        } else {
            /* no depth test, or after the shader (shader_flush): on oDepth, or on the
             * interpolated depth when the stencil is on */
            const int late = fs->ztest && fs->stencil && L->depth < 0;
            for (int i = 0; i < n; i++) {
                idx[i] = (uint8_t)i;
                zq[i] = late && dclass != DEPTH_32F ? depth_at(&row, off + i, scale) : 0;
                zf[i] = late && dclass == DEPTH_32F ? (float)sat_d(row.zrow + row.dzdx * (double)(off + i)) : 0.0f;
            }
            m = n;
        }
        if (!m) continue;
        /* the inputs of the whole batch, one array each (loops the compiler vectorises; the
         * span code's arithmetic, so a varying comes out as the fixed-function spans give it) */
        float fi[BATCH], w[BATCH], in[ARRAY_LEN(L->pin)][BATCH];
        /* whole groups of 8 (the arrays hold BATCH; values past n are computed and unused), so
         * every loop is straight vector code for the short spans of small triangles */
        const int nn = (n + 7) & ~7;
#define EACH8(body) for (int i0 = 0; i0 < nn; i0 += 8) for (int i = i0; i < i0 + 8; i++) { body; }
        EACH8(fi[i] = (float)(off + i))
        if (persp) EACH8(w[i] = 1.0f / (row.iw + row.diw * fi[i]))
        const uint32_t npin = L->npin;          /* at most ARRAY_LEN(L->pin): check_shaders */
        for (uint32_t q = 0; q < npin; q++) {
            const struct d3d9emu_psrc *pin = &L->pin[q];
            float *o = in[q];
            switch (pin->kind) {
            case D3D9EMU_PIN_VARYING: {
                const int j = pin->index;
                const float v = row.v[j], dv = row.dv[j];
                if ((flat >> j) & 1) {
                    const float f = t->flat[j];
                    EACH8(o[i] = f)
                } else if (persp) {
                    EACH8(o[i] = (v + dv * fi[i]) * w[i])
                } else {
                    /* the product exact in double, one rounding to float but for a rare tie:
                     * what the span code's fused madd gives, on every build (FMA or not) */
                    EACH8(o[i] = (float)((double)dv * (double)fi[i] + (double)v))
                }
                if (pin->sat) EACH8(o[i] = sat(o[i]))
                EACH8(o[i] = flush_denormal(o[i]))
                break;
            }
            case D3D9EMU_PIN_POS_X:
                EACH8(o[i] = (float)(xc + i))
                break;
            case D3D9EMU_PIN_POS_Y:
                EACH8(o[i] = (float)y)
                break;
            case D3D9EMU_PIN_FACE:
                EACH8(o[i] = t->face)
                break;
            default: {
                const float v = flush_denormal(pin->value);
                EACH8(o[i] = v)
                break;
            }
            }
        }
#undef EACH8
        /* the fragments that passed, into the block's lanes */
        for (int p0 = 0; p0 < m;) {
            const int base = b->n, k = m - p0 < LANES - base ? m - p0 : LANES - base;
            const uint8_t *sel = idx + p0;
            for (int p = 0; p < k; p++) {
                const int i = sel[p];
                b->x[base + p] = xc + i;
                b->y[base + p] = y;
                b->zq[base + p] = zq[i];
                b->zf[base + p] = zf[i];
                b->ccw[base + p] = (uint8_t)t->ccw;
            }
            for (uint32_t q = 0; q < npin; q++) {
                float *dst = regs + (size_t)L->pin[q].reg * LANES + base;
                const float *o = in[q];
                for (int p = 0; p < k; p++) dst[p] = o[sel[p]];
            }
            b->n = base + k;
            p0 += k;
            if (b->n == LANES) shader_flush(r);
        }
    }
}

/* One fragment of a line or point with its final varyings (fragment_single has checked the
 * raster rectangle and the row). */
void shader_fragment(struct raster *r, int x, int y, double z, const float *var)
{
    const struct draw_state *d = r->d;
    const struct frag_state *fs = &d->fs;
    const struct d3d9emu_target *tg = &d->target;
    struct ps_block *b = &r->blk;
    if (b->n && waiting(b, y, x, x)) shader_flush(r);
    b->seq = 0;                 /* not a triangle's: the next triangle computes its box anew */
    uint32_t zq = 0;
    float zf = 0.0f;
    if (fs->ztest && d->link.depth < 0) {
        uint8_t *drow = tg->depth + (size_t)y * tg->depth_pitch;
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
        if (!pass && !fs->stencil) return;   /* with the stencil, tested again in shader_flush */
    }
    const int l = b->n;
    b->x[l] = x;
    b->y[l] = y;
    b->zq[l] = zq;
    b->zf[l] = zf;
    b->ccw[l] = 0;                             /* lines and points: the clockwise stencil */
    fill_lane(r, l, x, y, 1.0f, var);          /* vFace is +1 for lines and points */
    if (++b->n == LANES) shader_flush(r);
}
