/* draw.c - d3d9emu_draw and d3d9emu_process_vertices: validate, derive, run the pipeline.
 *
 * A draw is validated first: the index list is read once, every index is checked against the
 * vertex limit before any vertex is fetched (nothing outside a stream is ever read), and the
 * range of vertex numbers it names is the run of vertices that fetch and the vertex stage
 * process. Then the device state is derived into the draw's snapshot (derive_state), and the
 * pipeline runs over the run (run_pipeline): on this thread, or shared with the worker as the
 * thread policy in schedule.c decides.
 */
#include "context.h"

/* The run [first, first + n) of vertex numbers the draw touches; 0 on an index error. */
static int vertex_run(struct context *ctx, const struct d3d9emu_draw *draw, uint64_t nidx,
                      uint32_t *first, uint32_t *n)
{
    const int64_t limit = draw->vertex_limit;
    if (draw->index_size == 0) {
        uint64_t last = (uint64_t)draw->first_vertex + nidx - 1;
        if ((int64_t)last >= limit) {
            ctx->error.index_position = -1;
            ctx->error.vertex = (int64_t)last;
            return 0;
        }
        *first = draw->first_vertex;
        *n = (uint32_t)nidx;
        return 1;
    }
    /* the smallest and largest index; only a draw with a bad index is scanned again, for
     * the first bad one */
    uint32_t imin, imax;
    index_range(draw, 0, nidx, &imin, &imax);
    const int64_t base = draw->base_vertex, lo = base + imin, hi = base + imax;
    if (lo < 0 || hi >= limit) {
        for (uint64_t k = 0; k < nidx; k++) {
            int64_t v = base + (draw->index_size == 2 ? (int64_t)((const uint16_t *)draw->indices)[k]
                                                      : (int64_t)((const uint32_t *)draw->indices)[k]);
            if (v < 0 || v >= limit) {
                ctx->error.index_position = (int64_t)k;
                ctx->error.vertex = v;
                return 0;
            }
        }
    }
    *first = (uint32_t)lo;
    *n = (uint32_t)(hi - lo + 1);
    return 1;
}

/* What a draw may do, checked before anything is read: the run of vertices it names. */
static HRESULT validate_draw(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t *first,
                             uint32_t *n)
{
    ctx->error.index_position = -1;
    ctx->error.vertex = -1;
    if (!draw->decl) return (HRESULT)D3DERR_INVALIDCALL;
    /* a vertex shader reads what it declares; anything else needs a position */
    const struct d3d9emu_state *s = &ctx->dev.state;
    const int vs = s->link && s->vs.shader && !draw->decl->pretransformed;
    if (!vs && draw->decl->position < 0) return (HRESULT)D3DERR_INVALIDCALL;
    if (!check_shaders(s, draw->decl)) return (HRESULT)D3DERR_INVALIDCALL;
    uint64_t nidx = primitive_vertices(draw->primitive_type, draw->primitive_count);
    if (nidx == 0) return (HRESULT)D3DERR_INVALIDCALL;
    if (draw->index_size != 0 && draw->index_size != 2 && draw->index_size != 4)
        return (HRESULT)D3DERR_INVALIDCALL;
    if (!vertex_run(ctx, draw, nidx, first, n)) return (HRESULT)D3DERR_INVALIDCALL;
    return D3D_OK;
}

/* The draw's snapshot; when every one is held by a job, after waiting for the jobs. */
static struct draw_state *derive(struct context *ctx, const struct d3d9emu_vdecl *decl)
{
    struct draw_state *d = derive_state(&ctx->dev, decl);
    if (!d) {
        finish_draws(ctx);
        d = derive_state(&ctx->dev, decl);
    }
    return d;
}

HRESULT d3d9emu_draw(struct d3d9emu_context *c, const struct d3d9emu_draw *draw)
{
    struct context *ctx = (struct context *)c;
    uint32_t first, n;
    if (draw->primitive_count == 0) return D3D_OK;
    if (!ctx->dev.state.target.color) return (HRESULT)D3DERR_INVALIDCALL;
    HRESULT hr = validate_draw(ctx, draw, &first, &n);          /* validate */
    if (hr != D3D_OK) return hr;
    struct draw_state *d = derive(ctx, draw->decl);              /* derive */
    if (!d) return (HRESULT)E_OUTOFMEMORY;
    if (d->rx0 >= d->rx1 || d->ry0 >= d->ry1) {
        /* an empty raster rectangle (scissor, viewport, clipped to the target): nothing to
         * draw, on any path - the two-thread filter's cost bins assume rows exist */
        ctx->stats.draws++;
        return D3D_OK;
    }
    if ((d->vs_on || d->ps_on) && !reserve_vm_registers(ctx)) return (HRESULT)E_OUTOFMEMORY;
    hr = run_pipeline(ctx, d, draw, first, n);                   /* the pipeline, on one thread or two */
    if (hr == D3D_OK) ctx->stats.draws++;
    return hr;
}

HRESULT d3d9emu_process_vertices(struct d3d9emu_context *c, const struct d3d9emu_draw *draw,
                                 uint32_t count, struct d3d9emu_processed_vertex *out, double *clip)
{
    struct context *ctx = (struct context *)c;
    struct d3d9emu_draw pts = *draw;
    uint32_t first, n;
    finish_draws(ctx);
    pts.primitive_type = D3DPT_POINTLIST;
    pts.primitive_count = count;
    pts.index_size = 0;
    if (count == 0) return D3D_OK;
    HRESULT hr = validate_draw(ctx, &pts, &first, &n);
    if (hr != D3D_OK) return hr;
    const struct draw_state *derived = derive(ctx, pts.decl);
    if (!derived) return (HRESULT)E_OUTOFMEMORY;
    if (!reserve_scratch(&ctx->vs, n, derived)) return (HRESULT)E_OUTOFMEMORY;
    if ((derived->vs_on || derived->ps_on) && !reserve_vm_registers(ctx)) return (HRESULT)E_OUTOFMEMORY;
    struct draw_state d = *derived;
    if (d.link_on && d.nv != 8) return (HRESULT)D3DERR_INVALIDCALL;   /* COLOR0 and COLOR1, from Python */
    d.nv = 8;                      /* always report the specular colour, apart */
    d.fold_specular = 0;
    d.phong = 0;                   /* the lit colours, even when drawing would light per pixel */
    struct raster *r = &ctx->raster[0];
    raster_begin(r, &d, 0, 1);
    struct scratch *vs = &ctx->vs;
    fetch_inputs(&d, vs, &pts, first, 0, n);
    process_vertices(r, vs, pts.decl, 0, n);
    for (uint32_t i = 0; i < n; i++) {
        struct pvert *p = &vs->pv[i];
        /* vertices outside the clip volume were not projected by the vertex stage; at w = 0
         * the division gives inf or NaN, which is what x / w is there */
        if (!pts.decl->pretransformed && p->code != 0) project_vertex(&d, p);
        out[i].x = (float)p->sx;
        out[i].y = (float)p->sy;
        out[i].z = p->sz;
        out[i].rhw = p->rhw;
        memcpy(out[i].diffuse, vs->vary + (size_t)i * 8, 16);
        memcpy(out[i].specular, vs->vary + (size_t)i * 8 + 4, 16);
        if (clip) memcpy(clip + 4 * (size_t)i, p->clip, sizeof(p->clip));
    }
    return D3D_OK;
}

/* The vertices count primitives of a type use; 0 for an unknown type (Python's validation and
 * the reference device read the rule here). */
uint64_t d3d9emu_primitive_vertices(uint32_t type, uint64_t count)
{
    return primitive_vertices(type, count);
}
