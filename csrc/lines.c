/* lines.c - lines and points.
 *
 * Lines are clipped parametrically in clip space against the same planes as triangles, then
 * drawn with the diamond-exit rule on the snapped end points (the GDI-style rule D3D9 names
 * for non-antialiased lines): along the major axis, the pixel at integer position i is drawn
 * when the line exits its diamond, i.e. for start < i + 1/2 <= end; D3DRS_LASTPIXEL adds the
 * pixel of the end point. The minor coordinate is rounded half up. All of it is exact integer
 * arithmetic, so the reference device reproduces it pixel for pixel.
 * Points are squares of D3DRS_POINTSIZE (or the vertex PSIZE): pixel (i, j) is lit when
 * x - s/2 <= i < x + s/2 and likewise for j (docs/behaviour.md §1.6).
 */
#include "internal.h"

static void interpolate_vertex(const struct draw_state *d, const struct pvert *a, const struct pvert *b,
                               const float *va, const float *vb, double t, struct pvert *out,
                               float *vout)
{
    for (int j = 0; j < 4; j++) out->clip[j] = a->clip[j] + t * (b->clip[j] - a->clip[j]);
    for (int j = 0; j < d->nv; j++) vout[j] = (float)((double)va[j] + t * ((double)vb[j] - (double)va[j]));
    out->code = 0;
    project_vertex(d, out);
}

static void raster_line(struct raster *r, const struct pvert *a, const struct pvert *b, const float *va,
                        const float *vb, const float *flat)
{
    const struct draw_state *d = r->d;
    const int nv = d->nv;
    if (!screen_ok(a->sx, a->sy) || !screen_ok(b->sx, b->sy)) return;
    int64_t X0 = snap(a->sx), Y0 = snap(a->sy), X1 = snap(b->sx), Y1 = snap(b->sy);
    int64_t DX = X1 - X0, DY = Y1 - Y0;
    int64_t adx = DX < 0 ? -DX : DX, ady = DY < 0 ? -DY : DY;
    if (adx == 0 && ady == 0) return;
    const int xmajor = adx >= ady;
    /* major axis: M, minor axis: m */
    int64_t M0 = xmajor ? X0 : Y0, M1 = xmajor ? X1 : Y1, m0 = xmajor ? Y0 : X0;
    int64_t dM = M1 - M0, dm = xmajor ? DY : DX;
    int64_t first, last, step;
    if (dM > 0) {
        first = floor_px(M0 - HALF_SUBPIX) + 1;
        last = floor_px(M1 - HALF_SUBPIX) + (d->last_pixel ? 1 : 0);
        step = 1;
    } else {
        first = -floor_px(-(M0 + HALF_SUBPIX)) - 1;   /* ceil(...) - 1 */
        last = -floor_px(-(M1 + HALF_SUBPIX)) - (d->last_pixel ? 1 : 0);
        step = -1;
    }
    /* the rows/columns to visit stay within the raster rectangle */
    int64_t lo = xmajor ? d->rx0 : d->ry0, hi = (xmajor ? d->rx1 : d->ry1) - 1;
    if (step > 0) {
        if (first < lo) first = lo;
        if (last > hi) last = hi;
        if (first > last) return;
    } else {
        if (first > hi) first = hi;
        if (last < lo) last = lo;
        if (first < last) return;
    }
    int64_t sgn = dM < 0 ? -1 : 1;
    int64_t den = SUBPIX * dM * sgn;
    float var[MAXV];
    for (int64_t i = first;; i += step) {
        /* minor = floor((m(i) + 1/2)) with m(i) = m0 + (i - M0) dm / dM, exactly */
        int64_t num = (m0 * dM + (i * SUBPIX - M0) * dm + HALF_SUBPIX * dM) * sgn;
        int64_t j = floordiv64(num, den);
        double s = (double)(i * SUBPIX - M0) / (double)dM;
        if (s < 0.0) s = 0.0;
        if (s > 1.0) s = 1.0;
        double z = (double)a->sz + s * ((double)b->sz - (double)a->sz);
        /* D3DSHADE_FLAT: the provoking vertex's varyings, the COLOR ones when shaders link
         * the stages (flat_mask) */
        const uint64_t fm = flat ? d->flat_mask : 0;
        double iw = (double)a->rhw + s * ((double)b->rhw - (double)a->rhw);
        for (int k = 0; k < nv; k++) {
            if ((fm >> k) & 1) {
                var[k] = flat[k];
                continue;
            }
            double pa = (double)va[k] * a->rhw, pb = (double)vb[k] * b->rhw;
            var[k] = (float)((pa + s * (pb - pa)) / iw);
        }
        int px = (int)(xmajor ? i : j), py = (int)(xmajor ? j : i);
        fragment_single(r, px, py, z, var);
        if (i == last) break;
    }
}

void draw_line(struct raster *r, const struct pvert *a, const struct pvert *b, const float *va, const float *vb,
               const float *provoking)
{
    const struct draw_state *d = r->d;
    uint32_t ca = a->code, cb = b->code;
    if ((ca | cb) & CLIP_INVALID) return;
    if (ca & cb) return;
    if ((ca | cb) == 0) {
        raster_line(r, a, b, va, vb, provoking);
        return;
    }
    double t0 = 0.0, t1 = 1.0;
    for (int pl = 0; pl < CLIP_PLANES; pl++) {
        if (!((ca | cb) & (1u << pl))) continue;
        double da = plane_distance(d, pl, a->clip), db = plane_distance(d, pl, b->clip);
        if (da < 0.0 && db < 0.0) return;
        if (da < 0.0) t0 = fmax(t0, da / (da - db));
        else if (db < 0.0) t1 = fmin(t1, da / (da - db));
    }
    if (t0 > t1) return;
    struct pvert na, nb;
    float fa[MAXV], fb[MAXV];
    const struct pvert *pa = a, *pb = b;
    const float *qa = va, *qb = vb;
    /* Cut ends are interpolated; an end kept because its cut rounded to t = 0 or 1 may still be
     * outside the volume, where the vertex stage did not project it: project it here (at
     * w = 0 that is inf, and the line is dropped). */
    if (t0 > 0.0) { interpolate_vertex(d, a, b, va, vb, t0, &na, fa); pa = &na; qa = fa; }
    else if (ca) { na = *a; project_vertex(d, &na); pa = &na; }
    if (t1 < 1.0) { interpolate_vertex(d, a, b, va, vb, t1, &nb, fb); pb = &nb; qb = fb; }
    else if (cb) { nb = *b; project_vertex(d, &nb); pb = &nb; }
    raster_line(r, pa, pb, qa, qb, provoking);
}

void draw_point(struct raster *r, const struct pvert *p, const float *var)
{
    const struct draw_state *d = r->d;
    if (p->code != 0) return;    /* the centre is outside the clip volume */
    float size = p->psize;
    if (!(size == size)) return;
    if (size < d->point_min) size = d->point_min;
    if (size > d->point_max) size = d->point_max;
    if (size > D3D9EMU_MAX_POINT_SIZE) size = D3D9EMU_MAX_POINT_SIZE;
    if (!(size > 0.0f) || !screen_ok(p->sx, p->sy)) return;
    int64_t half = (int64_t)floor((double)size * HALF_SUBPIX + 0.5);
    int64_t X = snap(p->sx), Y = snap(p->sy);
    int64_t i0 = -floor_px(-(X - half)), i1 = -floor_px(-(X + half)) - 1;
    int64_t j0 = -floor_px(-(Y - half)), j1 = -floor_px(-(Y + half)) - 1;
    if (i0 < d->rx0) i0 = d->rx0;
    if (j0 < d->ry0) j0 = d->ry0;
    if (i1 > d->rx1 - 1) i1 = d->rx1 - 1;
    if (j1 > d->ry1 - 1) j1 = d->ry1 - 1;
    for (int64_t j = j0; j <= j1; j++)
        for (int64_t i = i0; i <= i1; i++) fragment_single(r, (int)i, (int)j, p->sz, var);
}
