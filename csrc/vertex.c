/* vertex.c - the vertex stage: transform, clip codes, colours.
 *
 * Consumes: fetched inputs (fetch.c) and the draw's snapshot. Produces: one struct pvert per
 * vertex (clip-space position in double, screen position where the vertex is inside the clip
 * volume) and its varyings: diffuse rgba - with SPECULARENABLE, diffuse + specular rgb and
 * diffuse alpha. D3D9 adds the specular rgb to the interpolated colour after texturing
 * (docs/behaviour.md §2.8); with no texture stage to come between, and interpolation linear
 * (flat shading takes both from one vertex, clipping cuts edges linearly), the sum may as well
 * be formed per vertex: half the varyings to set up and interpolate. (The specular alpha only
 * carries the fog factor, and fog is not emulated.) ProcessVertices, which reports both
 * colours, keeps them apart in 8 varyings.
 * Positions are transformed in double by the premultiplied World x View x Projection so the
 * reference device, which repeats these operations in float64, snaps to the same sub-pixel.
 */
#include "internal.h"

#if HAVE_AVX512
/* The transform, clip codes, projection and snapping of up to 8 vertices (the lanes of live)
 * in double lanes: the scalar loop's operations in its order (no FMA, correctly rounded
 * division), so every field it writes is bit-identical to clip_code, project_vertex and
 * snap_vertex's. Fields the scalar loop leaves alone (the projection of a vertex outside the
 * clip volume) are left alone too. */
static void transform_block8(const struct draw_state *d, const float (*pos)[4], struct pvert *pv, __mmask8 live)
{
    const __m256i idx = _mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28);
    __m512d q[4], c[4];
    for (int k = 0; k < 4; k++)
        q[k] = _mm512_cvtps_pd(_mm256_mmask_i32gather_ps(_mm256_setzero_ps(), live, idx, pos[0] + k, 4));
    const double (*m)[4] = d->wvp;
    for (int j = 0; j < 4; j++)
        c[j] = _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(q[0], _mm512_set1_pd(m[0][j])),
                                                         _mm512_mul_pd(q[1], _mm512_set1_pd(m[1][j]))),
                                           _mm512_mul_pd(q[2], _mm512_set1_pd(m[2][j]))),
                             _mm512_mul_pd(q[3], _mm512_set1_pd(m[3][j])));
    /* clip_code: NaN or infinite (fpclass QNaN, +inf, -inf, SNaN), else one bit per plane */
    __mmask8 bad = 0;
    for (int j = 0; j < 4; j++) bad |= _mm512_fpclass_pd_mask(c[j], 0x99);
    const __m512d dist[CLIP_PLANES] = {
        _mm512_sub_pd(c[3], _mm512_set1_pd(W_EPSILON)),
        c[2],
        _mm512_sub_pd(c[3], c[2]),
        _mm512_sub_pd(c[0], _mm512_mul_pd(_mm512_set1_pd(d->gb_xlo), c[3])),
        _mm512_sub_pd(_mm512_mul_pd(_mm512_set1_pd(d->gb_xhi), c[3]), c[0]),
        _mm512_sub_pd(c[1], _mm512_mul_pd(_mm512_set1_pd(d->gb_ylo), c[3])),
        _mm512_sub_pd(_mm512_mul_pd(_mm512_set1_pd(d->gb_yhi), c[3]), c[1]),
    };
    __m256i code = _mm256_setzero_si256();
    for (int i = 0; i < CLIP_PLANES; i++) {
        const __mmask8 out = _mm512_cmp_pd_mask(dist[i], _mm512_setzero_pd(), _CMP_LT_OQ);
        code = _mm256_mask_or_epi32(code, out, code, _mm256_set1_epi32(1 << i));
    }
    code = _mm256_mask_mov_epi32(code, bad, _mm256_set1_epi32(CLIP_INVALID));
    /* project_vertex and snap_vertex */
    const __m512d one = _mm512_set1_pd(1.0);
    const __m512d sx = _mm512_add_pd(_mm512_set1_pd(d->vx), _mm512_mul_pd(_mm512_add_pd(one, _mm512_div_pd(c[0], c[3])),
                                                                            _mm512_set1_pd(d->vw * 0.5)));
    const __m512d sy = _mm512_add_pd(_mm512_set1_pd(d->vy), _mm512_mul_pd(_mm512_sub_pd(one, _mm512_div_pd(c[1], c[3])),
                                                                            _mm512_set1_pd(d->vh * 0.5)));
    const __m512d minz = _mm512_set1_pd((double)d->minz), range = _mm512_set1_pd((double)d->maxz - (double)d->minz);
    const __m256 sz = _mm512_cvtpd_ps(_mm512_add_pd(minz, _mm512_mul_pd(_mm512_div_pd(c[2], c[3]), range)));
    const __m256 rhw = _mm512_cvtpd_ps(_mm512_div_pd(one, c[3]));
    const __m512d lim = _mm512_set1_pd(2.0 * D3D9EMU_GUARD_BAND), sub = _mm512_set1_pd((double)SUBPIX),
                  halfp = _mm512_set1_pd(0.5);
    const __mmask8 on = _mm512_cmp_pd_mask(_mm512_abs_pd(sx), lim, _CMP_LE_OQ) &
                        _mm512_cmp_pd_mask(_mm512_abs_pd(sy), lim, _CMP_LE_OQ);
    const int rnd = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
    const __m512i X = _mm512_maskz_cvttpd_epi64(on, _mm512_roundscale_pd(_mm512_add_pd(_mm512_mul_pd(sx, sub), halfp), rnd));
    const __m512i Y = _mm512_maskz_cvttpd_epi64(on, _mm512_roundscale_pd(_mm512_add_pd(_mm512_mul_pd(sy, sub), halfp), rnd));

    double cl[4][8], fsx[8], fsy[8];
    int64_t fX[8], fY[8];
    float fsz[8], frhw[8];
    uint32_t fcode[8];
    for (int j = 0; j < 4; j++) _mm512_storeu_pd(cl[j], c[j]);
    _mm512_storeu_pd(fsx, sx);
    _mm512_storeu_pd(fsy, sy);
    _mm512_storeu_si512(fX, X);
    _mm512_storeu_si512(fY, Y);
    _mm256_storeu_ps(fsz, sz);
    _mm256_storeu_ps(frhw, rhw);
    _mm256_storeu_si256((__m256i *)fcode, code);
    for (unsigned k = live; k; k &= k - 1) {
        const int l = __builtin_ctz(k);
        struct pvert *o = &pv[l];
        for (int j = 0; j < 4; j++) o->clip[j] = cl[j][l];
        o->code = fcode[l];
        if (o->code) continue;
        o->sx = fsx[l];
        o->sy = fsy[l];
        o->sz = fsz[l];
        o->rhw = frhw[l];
        o->on_screen = (on >> l) & 1;
        o->X = fX[l];
        o->Y = fY[l];
    }
}
#endif

static void unlit_vertices(const struct draw_state *d, const struct d3d9emu_vdecl *decl, const struct fetched *in,
                           uint32_t n, float *vary, int nv);

/* The vertex stage for local vertices [k0, k1) (threads take disjoint ranges). */
void process_vertices(struct raster *r, struct scratch *vs, const struct d3d9emu_vdecl *decl, uint32_t k0,
                      uint32_t k1)
{
    const struct draw_state *d = r->d;
    if (d->vs_on) {
        shader_vertices(r, vs, k0, k1);       /* vertex_shader.c */
        return;
    }
    /* with a linkage, the fixed-function colours go to ext, 8 a vertex, for link_ff_vertices */
    const int nv = d->link_on ? 8 : d->nv;
    const uint32_t n = k1 - k0;
    uint32_t n_done = 0;         /* vertices the SIMD transform has done */
    struct fetched view = {vs->in.pos + k0, vs->in.normal + k0, vs->in.color0 + k0, vs->in.color1 + k0,
                           vs->in.psize + k0};
    const struct fetched *in = &view;
    struct pvert *pv = vs->pv + k0;
    float *vary = (d->link_on ? ext_array(vs, d->link.nfetch)[0] : vs->vary) + (size_t)k0 * nv;

    if (decl->pretransformed) {
        /* XYZRHW: x, y are screen pixels, z is depth, rhw = 1/w (0 read as 1, as Wine and
         * DXVK do, docs/behaviour.md §6.5). Clip coordinates are rebuilt only for clipping. */
        const double sx = 2.0 / d->vw, sy = 2.0 / d->vh, gb = D3D9EMU_GUARD_BAND;
        const double zscale = (double)d->maxz - (double)d->minz;
        for (uint32_t i = 0; i < n; i++) {
            const float *q = in->pos[i];
            struct pvert *o = &pv[i];
            double rhw = q[3] == 0.0f ? 1.0 : (double)q[3];
            double cw = 1.0 / rhw;
            o->clip[0] = (((double)q[0] - d->vx) * sx - 1.0) * cw;
            o->clip[1] = (1.0 - ((double)q[1] - d->vy) * sy) * cw;
            o->clip[2] = (double)q[2] * cw;
            o->clip[3] = cw;
            o->sx = q[0];
            o->sy = q[1];
            snap_vertex(o);
            o->sz = (float)((double)d->minz + (double)q[2] * zscale);
            o->rhw = (float)rhw;
            /* the clip planes tested on the screen values directly (exact, no divisions) */
            uint32_t code = 0;
            if (!(rhw > 0.0)) code |= CLIP_W;
            if (d->pt_zclip && q[2] < 0.0f) code |= CLIP_NEAR;
            if (d->pt_zclip && q[2] > 1.0f) code |= CLIP_FAR;
            if (q[0] < -gb) code |= CLIP_LEFT;
            if (q[0] > gb) code |= CLIP_RIGHT;
            if (q[1] > gb) code |= CLIP_BOTTOM;
            if (q[1] < -gb) code |= CLIP_TOP;
            if (!isfinite(q[0]) || !isfinite(q[1]) || !isfinite(q[2]) || !isfinite(q[3]) ||
                !isfinite(cw))
                code = CLIP_INVALID;
            o->code = code;
        }
    } else {
        const double (*m)[4] = d->wvp;
#if HAVE_AVX512
        if (!(d->options & (D3D9EMU_OPT_NO_SIMD | D3D9EMU_OPT_FORCE_GENERIC))) {
            for (uint32_t i = 0; i < n; i += 8) {
                const __mmask8 live = n - i >= 8 ? (__mmask8)0xff : (__mmask8)((1u << (n - i)) - 1);
                transform_block8(d, in->pos + i, pv + i, live);
            }
            n_done = n;
        }
#endif
        for (uint32_t i = n_done; i < n; i++) {
            const float *q = in->pos[i];
            double x = q[0], y = q[1], z = q[2], w = q[3];
            struct pvert *o = &pv[i];
            for (int j = 0; j < 4; j++)
                o->clip[j] = x * m[0][j] + y * m[1][j] + z * m[2][j] + w * m[3][j];
            o->code = clip_code(d, o->clip);
            if (o->code == 0) project_vertex(d, o);
        }
    }
    if (decl->psize >= 0) {
        for (uint32_t i = 0; i < n; i++) pv[i].psize = in->psize[i];
    } else {
        for (uint32_t i = 0; i < n; i++) pv[i].psize = d->point_size;
    }

    if (d->phong) {
        phong_vertices(r, in, n, vary, nv);
        return;
    }
    if (d->lit) light_vertices(r, decl, in, n, vary, nv);
    else unlit_vertices(d, decl, in, n, vary, nv);
    if (d->link_on) link_ff_vertices(r, vs, k0, k1);      /* vertex_shader.c */
}

/* Lighting off or pre-transformed: the vertex colours, else white and black (docs/behaviour.md §3.6). */
static void unlit_vertices(const struct draw_state *d, const struct d3d9emu_vdecl *decl, const struct fetched *in,
                           uint32_t n, float *vary, int nv)
{
    const int fold = d->fold_specular && decl->color[1] >= 0;
    for (uint32_t i = 0; i < n; i++) {
        float *o = vary + (size_t)i * nv;
        if (decl->color[0] >= 0) memcpy(o, in->color0[i], 16);
        else o[0] = o[1] = o[2] = o[3] = 1.0f;
        if (fold)
            for (int j = 0; j < 3; j++) o[j] += in->color1[i][j];
        if (nv > 4) {
            if (decl->color[1] >= 0) memcpy(o + 4, in->color1[i], 16);
            else o[4] = o[5] = o[6] = o[7] = 0.0f;
        }
    }
}
