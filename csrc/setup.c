/* setup.c - triangle setup on fixed-point coordinates and row traversal.
 *
 * Consumes: three projected vertices and their varyings. Produces: calls of the chosen span
 * function, one per covered row, with the exact first and last covered pixel.
 * Positions snap to 1/SUBPIX pixel. Each edge a->b has the exact integer edge function
 * E(p) = dx (py - ay) - dy (px - ax), positive inside a clockwise (y-down) triangle; a pixel
 * centre (integer coordinates, D3D9 convention) is covered when E > 0 on all three edges,
 * or E == 0 on a top or left edge (the top-left rule). Per row, each edge bounds x by
 * floor(n / d); n advances by a constant per row, so the bound is stepped with a quotient
 * and remainder instead of a division.
 */
#include "internal.h"

static void edge_init(struct edge *e, int64_t ax, int64_t ay, int64_t bx, int64_t by, int row0)
{
    int64_t dx = bx - ax, dy = by - ay;
    int top_left = dy < 0 || (dy == 0 && dx > 0);
    int64_t k = dx * ((int64_t)row0 * SUBPIX - ay) + dy * ax - (top_left ? 0 : 1);
    int64_t step = dx * SUBPIX;
    /* covered iff SUBPIX * dy * x <= k */
    if (dy == 0) {
        e->kind = EDGE_FLAT;
        e->n = k;
        e->dn = step;
        return;
    }
    int64_t n;
    if (dy > 0) {
        e->kind = EDGE_UPPER;
        e->d = dy * SUBPIX;
        n = k;
    } else {
        e->kind = EDGE_LOWER;               /* x >= ceil(-k / d) = floor((-k + d - 1) / d) */
        e->d = -dy * SUBPIX;
        n = -k + e->d - 1;
        step = -step;
    }
    e->q = floordiv64(n, e->d);
    e->r = n - e->q * e->d;
    e->qs = floordiv64(step, e->d);
    e->rs = step - e->qs * e->d;
}

static inline void edge_step(struct edge *e)
{
    if (e->kind == EDGE_FLAT) {
        e->n += e->dn;
        return;
    }
    e->q += e->qs;
    e->r += e->rs;
    if (e->r >= e->d) {
        e->r -= e->d;
        e->q++;
    }
}

static inline int64_t min64(int64_t a, int64_t b) { return a < b ? a : b; }
static inline int64_t max64(int64_t a, int64_t b) { return a > b ? a : b; }

void setup_and_raster(struct raster *r, const struct pvert *v[3], const float *var[3], const float *provoking,
                      int64_t expect_sign)
{
    const struct draw_state *d = r->d;
    if (rows_shared(r)) {
        /* The other thread's triangle? A conservative row range, before any setup work
         * (comparisons, not fmin/fmax: those are library calls without -ffinite-math-only). */
        const double ya = v[0]->sy, yb = v[1]->sy, yc = v[2]->sy;
        double y0 = ya < yb ? ya : yb, y1 = ya > yb ? ya : yb;
        y0 = y0 < yc ? y0 : yc;
        y1 = y1 > yc ? y1 : yc;
        const double lim = 2.0 * D3D9EMU_GUARD_BAND;
        if (!(y0 >= -lim && y1 <= lim)) return;   /* setup would drop it too (screen_ok) */
        if (!owns_rows(r, (int)y0 - 1, (int)y1 + 1)) return;
    }
    int64_t X[3], Y[3];
    for (int i = 0; i < 3; i++) {
        if (!v[i]->on_screen) return;
        X[i] = v[i]->X;
        Y[i] = v[i]->Y;
    }
    int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (expect_sign == 0) {
        if (culled(d->cull, area)) return;
    } else if (area == 0 || (area > 0) != (expect_sign > 0)) {
        return;     /* a sliver of a clipped polygon that snapping turned over (or flattened) */
    }
    const float face = area > 0 ? 1.0f : -1.0f;   /* vFace, before the winding is made clockwise */
    int o1 = 1, o2 = 2;
    const int ccw = area < 0;
    if (area < 0) {             /* traverse everything as clockwise */
        o1 = 2; o2 = 1;
        area = -area;
    }
    const int order[3] = {0, o1, o2};

    int64_t ymin = min64(Y[0], min64(Y[1], Y[2])), ymax = max64(Y[0], max64(Y[1], Y[2]));
    int64_t xmin = min64(X[0], min64(X[1], X[2])), xmax = max64(X[0], max64(X[1], X[2]));
    int64_t row0 = max64(floor_px(ymin + SUBPIX - 1), d->ry0);
    int64_t row1 = min64(floor_px(ymax), d->ry1 - 1);
    int64_t col0 = max64(floor_px(xmin + SUBPIX - 1), d->rx0);
    int64_t col1 = min64(floor_px(xmax), d->rx1 - 1);
    if (row0 > row1 || col0 > col1) return;
    if (owns_row(r, (int)row0)) r->stats.triangles_rasterized++;   /* counted once */
    if (!owns_rows(r, (int)row0, (int)row1)) return;   /* all in the other thread's rows */

    struct tri t;
    t.face = face;
    t.seq = ++r->tri_seq;

    /* Plane equations for depth, 1/w and the varyings, from the snapped positions, evaluated
     * at the anchor (col0, row0). */
    const struct pvert *p0 = v[order[0]], *p1 = v[order[1]], *p2 = v[order[2]];
    const float *v0 = var[order[0]], *v1 = var[order[1]], *v2 = var[order[2]];
    double x0 = X[order[0]] / (double)SUBPIX, y0 = Y[order[0]] / (double)SUBPIX;
    double ex1 = X[order[1]] / (double)SUBPIX - x0, ey1 = Y[order[1]] / (double)SUBPIX - y0;
    double ex2 = X[order[2]] / (double)SUBPIX - x0, ey2 = Y[order[2]] / (double)SUBPIX - y0;
    double ia = (double)(SUBPIX * SUBPIX) / (double)area;
    const double rx = (double)col0 - x0, ry = (double)row0 - y0;
    t.col0 = (int)col0;
    t.ccw = ccw;
#define PLANE(a0, a1, a2, A, DX, DY)                                   \
    do {                                                               \
        double d1 = (double)(a1) - (double)(a0), d2 = (double)(a2) - (double)(a0); \
        DX = (d1 * ey2 - d2 * ey1) * ia;                               \
        DY = (d2 * ex1 - d1 * ex2) * ia;                               \
        A = (double)(a0) + DX * rx + DY * ry;                          \
    } while (0)
    PLANE(p0->sz, p1->sz, p2->sz, t.rz, t.dzdx, t.dzdy);
    /* Unorm depth walks in exact 64-bit fixed point when the numbers fit, so long rows and
     * tall triangles accumulate no rounding: walk indices stay below 2^15 (the guard band),
     * so |Z| < 2^60 and slopes below 2^46 (a quarter of the depth range per pixel, only ever
     * exceeded by slivers, which take the double path) keep every sum below 2^63. */
    const struct frag_state *fs = &d->fs;
    const double unit = fs->zscale * (double)(1ll << Z_FRAC);
    const double zr = t.rz * unit, zx = t.dzdx * unit, zy = t.dzdy * unit;
    t.zint = fs->dclass != DEPTH_32F && fabs(zr) < 0x1p60 && fabs(zx) < 0x1p46 && fabs(zy) < 0x1p46;
    t.Z = t.dZx = t.dZy = 0;
    t.zmax = (int64_t)fs->zscale;
    if (t.zint) {
        t.Z = (int64_t)llrint(zr) + (1ll << (Z_FRAC - 1));
        t.dZx = (int64_t)llrint(zx);
        t.dZy = (int64_t)llrint(zy);
    }
    double diwdx;
    PLANE(p0->rhw, p1->rhw, p2->rhw, t.riw, diwdx, t.diwdy);
    t.diwdx = (float)diwdx;
    t.persp = !(p0->rhw == p1->rhw && p1->rhw == p2->rhw);
    const int nv = d->nv;
    /* the varyings' planes, as plain loops over the varyings so they vectorise (each element's
     * arithmetic is PLANE's, in the same order) */
    double a0[MAXV], a1[MAXV], a2[MAXV];
    const double w0 = t.persp ? p0->rhw : 1.0, w1 = t.persp ? p1->rhw : 1.0, w2 = t.persp ? p2->rhw : 1.0;
    if (t.persp) {
        for (int j = 0; j < nv; j++) {
            a0[j] = (double)v0[j] * w0;
            a1[j] = (double)v1[j] * w1;
            a2[j] = (double)v2[j] * w2;
        }
    } else {
        for (int j = 0; j < nv; j++) {
            a0[j] = v0[j];
            a1[j] = v1[j];
            a2[j] = v2[j];
        }
    }
    for (int j = 0; j < nv; j++) {
        double d1 = a1[j] - a0[j], d2 = a2[j] - a0[j];
        double dx = (d1 * ey2 - d2 * ey1) * ia;
        double dy = (d2 * ex1 - d1 * ex2) * ia;
        t.rv[j] = a0[j] + dx * rx + dy * ry;
        t.dady[j] = dy;
        t.dadx[j] = (float)dx;
    }
#undef PLANE
    if (d->fs.flat) memcpy(t.flat, provoking, (size_t)nv * sizeof(float));

    if (r->small && t.zint && xmax - xmin < 16 * SUBPIX && ymax - ymin < 16 * SUBPIX) {
        const int64_t cx[3] = {X[order[0]], X[order[1]], X[order[2]]};
        const int64_t cy[3] = {Y[order[0]], Y[order[1]], Y[order[2]]};
        r->small(r, &t, cx, cy, (int)row0, (int)row1);
        return;
    }
    for (int i = 0; i < 3; i++) {
        int a = order[i], b = order[(i + 1) % 3];
        edge_init(&t.e[i], X[a], Y[a], X[b], Y[b], (int)row0);
    }
    span_fn span = r->span;
    for (int64_t y = row0; y <= row1; y++) {
        int64_t xl = col0, xr = col1;
        int empty = 0;
        for (int i = 0; i < 3; i++) {
            const struct edge *e = &t.e[i];
            if (e->kind == EDGE_UPPER) xr = min64(xr, e->q);
            else if (e->kind == EDGE_LOWER) xl = max64(xl, e->q);
            else if (e->n < 0) empty = 1;
        }
        if (!empty && xl <= xr && owns_row(r, (int)y)) span(r, &t, (int)y, (int)xl, (int)xr);
        edge_step(&t.e[0]);
        edge_step(&t.e[1]);
        edge_step(&t.e[2]);
        /* next row's anchor values */
        t.rz += t.dzdy;
        t.Z += t.dZy;
        t.riw += t.diwdy;
        for (int j = 0; j < nv; j++) t.rv[j] += t.dady[j];
    }
}
