/* clip.c - primitive assembly, clipping and culling.
 *
 * Consumes: transformed vertices (vertex.c) and the draw's primitive type and indices.
 * Produces: triangles for setup.c (solid fill), or lines and points for lines.c.
 * Triangles inside the guard band go straight to setup; the rest are clipped in homogeneous
 * clip space (Sutherland-Hodgman in double) against the near and far planes, w > 0 and the
 * guard-band planes. Each cut is computed from the inside vertex toward the outside one, so
 * two triangles sharing an edge cut it at the same point and stay watertight.
 */
#include <string.h>
#include "internal.h"

struct cvert {
    struct pvert p;
    int fresh;              /* made by a cut: needs projection */
    float v[MAXV];
};

static uint32_t read_index(const struct d3d9emu_draw *draw, uint32_t k)
{
    if (draw->index_size == 2) return ((const uint16_t *)draw->indices)[k];
    return ((const uint32_t *)draw->indices)[k];
}

/* Vertex number of the k-th vertex of the draw, relative to the first transformed vertex. */
static inline uint32_t local_vertex(const struct d3d9emu_draw *draw, uint32_t k, uint32_t first)
{
    if (draw->index_size == 0) return draw->first_vertex + k - first;
    return (uint32_t)((int64_t)draw->base_vertex + read_index(draw, k) - first);
}

static int clip_polygon(const struct draw_state *d, uint32_t planes, struct cvert *poly, int n,
                        struct cvert *scratch)
{
    const int nv = d->nv;
    struct cvert *src = poly, *dst = scratch;
    for (int pl = 0; pl < CLIP_PLANES; pl++) {
        if (!(planes & (1u << pl))) continue;
        int m = 0;
        for (int i = 0; i < n; i++) {
            const struct cvert *a = &src[i], *b = &src[(i + 1) % n];
            double da = plane_distance(d, pl, a->p.clip), db = plane_distance(d, pl, b->p.clip);
            if (da >= 0.0) dst[m++] = *a;
            if ((da >= 0.0) != (db >= 0.0)) {
                const struct cvert *in = da >= 0.0 ? a : b, *out = da >= 0.0 ? b : a;
                double di = da >= 0.0 ? da : db, dout = da >= 0.0 ? db : da;
                double t = di / (di - dout);
                struct cvert *c = &dst[m++];
                for (int j = 0; j < 4; j++) c->p.clip[j] = in->p.clip[j] + t * (out->p.clip[j] - in->p.clip[j]);
                for (int j = 0; j < nv; j++)
                    c->v[j] = (float)((double)in->v[j] + t * ((double)out->v[j] - (double)in->v[j]));
                c->p.psize = in->p.psize;
                c->p.code = 0;
                c->fresh = 1;
            }
        }
        n = m;
        struct cvert *tmp = src; src = dst; dst = tmp;
        if (n < 3) return 0;
    }
    if (src != poly) memcpy(poly, src, (size_t)n * sizeof(*poly));
    return n;
}

static int64_t snapped_area(const struct pvert *a, const struct pvert *b, const struct pvert *c)
{
    if (!(a->on_screen && b->on_screen && c->on_screen)) return 0;
    const int64_t x0 = a->X, y0 = a->Y, x1 = b->X, y1 = b->Y, x2 = c->X, y2 = c->Y;
    return (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
}

/* Wireframe and point fill: the triangle's own edges or vertices, after culling. */
static void draw_outline(struct raster *r, const struct pvert *v[3], const float *var[3],
                         const float *provoking)
{
    const struct draw_state *d = r->d;
    if (d->fill == D3DFILL_POINT) {
        for (int i = 0; i < 3; i++) draw_point(r, v[i], d->fs.flat ? provoking : var[i]);
        return;
    }
    for (int i = 0; i < 3; i++) {
        int j = (i + 1) % 3;
        draw_line(r, v[i], v[j], var[i], var[j], d->fs.flat ? provoking : NULL);
    }
}

static void triangle_body(struct raster *r, const struct scratch *vs, uint32_t i0, uint32_t i1, uint32_t i2)
{
    const struct draw_state *d = r->d;
    const int nv = d->nv;
    const struct pvert *v[3] = {&vs->pv[i0], &vs->pv[i1], &vs->pv[i2]};
    const float *var[3] = {vs->vary + (size_t)i0 * nv, vs->vary + (size_t)i1 * nv, vs->vary + (size_t)i2 * nv};
    uint32_t c0 = v[0]->code, c1 = v[1]->code, c2 = v[2]->code;
    if ((c0 | c1 | c2) & CLIP_INVALID) return;
    if (c0 & c1 & c2) return;                    /* all outside one plane */
    const float *provoking = var[0];

    if ((c0 | c1 | c2) == 0) {
        if (d->fill == D3DFILL_SOLID) {
            setup_and_raster(r, v, var, provoking, 0);
        } else if (!culled(d->cull, snapped_area(v[0], v[1], v[2]))) {
            draw_outline(r, v, var, provoking);
        }
        return;
    }

    if (counts_primitives(r)) r->stats.triangles_clipped++;
    struct cvert poly[CLIP_PLANES + 4], scratch[CLIP_PLANES + 4];
    for (int i = 0; i < 3; i++) {
        poly[i].p = *v[i];
        poly[i].fresh = 0;
        memcpy(poly[i].v, var[i], (size_t)nv * sizeof(float));
    }
    int n = clip_polygon(d, c0 | c1 | c2, poly, 3, scratch);
    if (n < 3) return;
    for (int i = 0; i < n; i++)
        if (poly[i].fresh) project_vertex(d, &poly[i].p);
    /* Orientation of the whole clipped polygon: the exact sum of its fan's snapped areas. */
    int64_t area = 0;
    for (int i = 1; i + 1 < n; i++) area += snapped_area(&poly[0].p, &poly[i].p, &poly[i + 1].p);
    if (culled(d->cull, area)) return;
    if (d->fill != D3DFILL_SOLID) {
        draw_outline(r, v, var, provoking);      /* lines.c clips each original edge */
        return;
    }
    for (int i = 1; i + 1 < n; i++) {
        const struct pvert *t[3] = {&poly[0].p, &poly[i].p, &poly[i + 1].p};
        const float *tv[3] = {poly[0].v, poly[i].v, poly[i + 1].v};
        setup_and_raster(r, t, tv, provoking, area > 0 ? 1 : -1);
    }
}

static void triangle(struct raster *r, const struct scratch *vs, uint32_t i0, uint32_t i1, uint32_t i2)
{
    if (counts_primitives(r)) r->stats.triangles++;
    triangle_body(r, vs, i0, i1, i2);
}

/* Local vertex indices of triangle k of a list, strip or fan, in the assembled order. */
static inline void assemble_triangle(const struct d3d9emu_draw *draw, uint32_t k, uint32_t first,
                                     uint32_t out[3])
{
    switch (draw->primitive_type) {
    case D3DPT_TRIANGLESTRIP: {
        uint32_t a = local_vertex(draw, k, first), b = local_vertex(draw, k + 1, first);
        uint32_t c = local_vertex(draw, k + 2, first);
        out[0] = a;
        out[1] = (k & 1) ? c : b;
        out[2] = (k & 1) ? b : c;
        break;
    }
    case D3DPT_TRIANGLEFAN:
        out[0] = local_vertex(draw, k + 1, first);
        out[1] = local_vertex(draw, k + 2, first);
        out[2] = local_vertex(draw, 0, first);
        break;
    default:
        out[0] = local_vertex(draw, 3 * k, first);
        out[1] = local_vertex(draw, 3 * k + 1, first);
        out[2] = local_vertex(draw, 3 * k + 2, first);
        break;
    }
}

/* Raster cost estimates in units of a Gouraud pixel: setting up a triangle, and a pixel lit
 * per pixel (D3DSHADE_PHONG). Fitted so that the raster shares of bench/run.py's point_light
 * and point_light_phong settle near one half on two equal cores; the threads' measured
 * speeds correct the split for what the figures get wrong, draw by draw. */
#define SETUP_COST 16
#define PHONG_PIXEL_COST 64

/* A pixel's estimated cost in Gouraud pixels: per-pixel lighting, or a pixel shader (a
 * Gouraud pixel is about one VM word of the body). */
static inline uint64_t pixel_cost(const struct draw_state *d)
{
    if (d->ps_on) return 2 + (d->ps.vm->nwords - d->ps.vm->body) / 8;
    return d->phong ? PHONG_PIXEL_COST : 1;
}

/* Whether a solid triangle can cover a pixel: the cheap tests of triangle_body and setup
 * (invalid or wholly outside one plane; inside the guard band: culled, degenerate, or its box
 * missing the raster rectangle). Triangles that need clipping are kept for triangle_body.
 * For survivors, the rows the triangle may cover and its estimated cost; 2 for those that
 * need clipping. */
static int triangle_survives(const struct draw_state *d, const struct scratch *vs, const uint32_t idx[3], int *r0,
                             int *r1, uint64_t *cost)
{
    const struct pvert *a = &vs->pv[idx[0]], *b = &vs->pv[idx[1]], *c = &vs->pv[idx[2]];
    uint32_t c0 = a->code, c1 = b->code, c2 = c->code;
    if ((c0 | c1 | c2) & CLIP_INVALID) return 0;
    if (c0 & c1 & c2) return 0;
    if (c0 | c1 | c2) {
        /* to be clipped: it may land anywhere */
        *r0 = d->ry0;
        *r1 = d->ry1 - 1;
        *cost = 4 * SETUP_COST + (uint64_t)(d->rx1 - d->rx0) * (uint64_t)(d->ry1 - d->ry0) / 8 * pixel_cost(d);
        return 2;
    }
    if (!(a->on_screen && b->on_screen && c->on_screen)) return 0;
    const int64_t X0 = a->X, Y0 = a->Y, X1 = b->X, Y1 = b->Y, X2 = c->X, Y2 = c->Y;
    int64_t area = (X1 - X0) * (Y2 - Y0) - (X2 - X0) * (Y1 - Y0);
    if (culled(d->cull, area)) return 0;
    int64_t ymin = Y0 < Y1 ? (Y0 < Y2 ? Y0 : Y2) : (Y1 < Y2 ? Y1 : Y2);
    int64_t ymax = Y0 > Y1 ? (Y0 > Y2 ? Y0 : Y2) : (Y1 > Y2 ? Y1 : Y2);
    int64_t xmin = X0 < X1 ? (X0 < X2 ? X0 : X2) : (X1 < X2 ? X1 : X2);
    int64_t xmax = X0 > X1 ? (X0 > X2 ? X0 : X2) : (X1 > X2 ? X1 : X2);
    int64_t y0 = floor_px(ymin + SUBPIX - 1), y1 = floor_px(ymax);
    int64_t x0 = floor_px(xmin + SUBPIX - 1), x1 = floor_px(xmax);
    /* no pixel centre in its box, or the box off the raster rectangle (setup's test) */
    if (y0 > y1 || x0 > x1 || y0 > d->ry1 - 1 || y1 < d->ry0 || x0 > d->rx1 - 1 || x1 < d->rx0)
        return 0;
    *r0 = (int)(y0 > d->ry0 ? y0 : d->ry0);
    *r1 = (int)(y1 < d->ry1 - 1 ? y1 : d->ry1 - 1);
    /* pixels: half the doubled area in subpixel units (ignoring the parts off the raster) */
    uint64_t px = (uint64_t)(area < 0 ? -area : area) / (2 * SUBPIX * SUBPIX);
    *cost = SETUP_COST + pixel_cost(d) * px;
    return 1;
}

/* Threaded solid draws, first part: this thread filters triangles [k0, k1), lists the
 * survivors (3 local vertex indices each, in primitive order) and adds their estimated cost
 * to cost[], spread over their rows' bins. Returns how many survived. */
uint32_t filter_triangles(struct raster *r, const struct scratch *vs, const struct d3d9emu_draw *draw,
                          uint32_t first, uint32_t k0, uint32_t k1, struct survivor *out,
                          uint64_t cost[COST_BINS])
{
    const struct draw_state *d = r->d;
    const int shift = cost_bin_shift(d);
    memset(cost, 0, COST_BINS * sizeof(cost[0]));
    uint32_t m = 0;
    for (uint32_t k = k0; k < k1; k++) {
        uint32_t idx[3];
        int r0, r1;
        uint64_t c;
        assemble_triangle(draw, k, first, idx);
        const int kept = triangle_survives(d, vs, idx, &r0, &r1, &c);
        if (!kept) continue;
        struct survivor *o = &out[m++];
        o->v[0] = idx[0];
        o->v[1] = idx[1];
        o->v[2] = idx[2];
        /* one to be clipped may land on any row, and is walked by both threads (thread 0
         * counts it in stats.triangles_clipped) */
        o->r0 = kept == 2 ? INT32_MIN : r0;
        o->r1 = kept == 2 ? INT32_MAX : r1;
        const int b0 = (r0 - d->ry0) >> shift, b1 = (r1 - d->ry0) >> shift;
        if (b1 - b0 < 4) {
            cost[(b0 + b1) >> 1] += c;        /* small: its middle bin (no division) */
        } else {
            const uint64_t per = c / (uint64_t)(b1 - b0 + 1) + 1;
            for (int b = b0; b <= b1; b++) cost[b] += per;
        }
    }
    r->stats.triangles += k1 - k0;
    return m;
}

/* Second part: every thread draws (its rows of) the listed triangles, in list order. The
 * rows kept in the list spare a thread reading the vertices of the other thread's triangles
 * (often from the other core's cache). */
void draw_triangle_list(struct raster *r, const struct scratch *vs, const struct survivor *list,
                        uint32_t count)
{
    for (uint32_t m = 0; m < count; m++) {
        const struct survivor *t = &list[m];
        if (owns_rows(r, t->r0, t->r1)) triangle_body(r, vs, t->v[0], t->v[1], t->v[2]);
    }
    raster_end(r);
}

void draw_primitives(struct raster *r, const struct scratch *vs, const struct d3d9emu_draw *draw, uint32_t first)
{
    const uint32_t n = draw->primitive_count;
    const int nv = r->d->nv;
    switch (draw->primitive_type) {
    case D3DPT_TRIANGLELIST:
        for (uint32_t k = 0; k < n; k++)
            triangle(r, vs, local_vertex(draw, 3 * k, first), local_vertex(draw, 3 * k + 1, first),
                     local_vertex(draw, 3 * k + 2, first));
        break;
    case D3DPT_TRIANGLESTRIP:
        /* odd triangles are (k, k+2, k+1) so the whole strip keeps one winding (docs/behaviour.md §7.1) */
        for (uint32_t k = 0; k < n; k++) {
            uint32_t a = local_vertex(draw, k, first), b = local_vertex(draw, k + 1, first);
            uint32_t c = local_vertex(draw, k + 2, first);
            if (k & 1) triangle(r, vs, a, c, b);
            else triangle(r, vs, a, b, c);
        }
        break;
    case D3DPT_TRIANGLEFAN:
        /* (k+1, k+2, 0): the first vertex, which flat shading uses, is k+1 (docs/behaviour.md §2.3) */
        for (uint32_t k = 0; k < n; k++)
            triangle(r, vs, local_vertex(draw, k + 1, first), local_vertex(draw, k + 2, first),
                     local_vertex(draw, 0, first));
        break;
    case D3DPT_LINELIST:
    case D3DPT_LINESTRIP:
        for (uint32_t k = 0; k < n; k++) {
            uint32_t ka = draw->primitive_type == D3DPT_LINELIST ? 2 * k : k;
            uint32_t a = local_vertex(draw, ka, first), b = local_vertex(draw, ka + 1, first);
            const float *va = vs->vary + (size_t)a * nv, *vb = vs->vary + (size_t)b * nv;
            draw_line(r, &vs->pv[a], &vs->pv[b], va, vb, r->d->fs.flat ? va : NULL);
        }
        break;
    case D3DPT_POINTLIST:
        for (uint32_t k = 0; k < n; k++) {
            uint32_t a = local_vertex(draw, k, first);
            draw_point(r, &vs->pv[a], vs->vary + (size_t)a * nv);
        }
        break;
    default:
        break;
    }
    raster_end(r);
}
