/* draw.c - d3d9emu_draw and d3d9emu_process_vertices: one draw through every stage.
 *
 * The index list is read once up front: every index is checked against the vertex limit
 * before any vertex is fetched (nothing outside a stream is ever read), and the range of
 * vertex numbers it names is the run of vertices that fetch and the vertex stage process.
 */
#include "internal.h"

static uint64_t vertices_for(uint32_t type, uint64_t count)
{
    switch (type) {
    case D3DPT_POINTLIST: return count;
    case D3DPT_LINELIST: return 2 * count;
    case D3DPT_LINESTRIP: return count + 1;
    case D3DPT_TRIANGLELIST: return 3 * count;
    case D3DPT_TRIANGLESTRIP: case D3DPT_TRIANGLEFAN: return count + 2;
    default: return 0;
    }
}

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
    int64_t lo = INT64_MAX, hi = INT64_MIN;
    const int64_t base = draw->base_vertex;
    for (uint64_t k = 0; k < nidx; k++) {
        int64_t v = base + (draw->index_size == 2 ? (int64_t)((const uint16_t *)draw->indices)[k]
                                                  : (int64_t)((const uint32_t *)draw->indices)[k]);
        if (v < 0 || v >= limit) {
            ctx->error.index_position = (int64_t)k;
            ctx->error.vertex = v;
            return 0;
        }
        if (v < lo) lo = v;
        if (v > hi) hi = v;
    }
    *first = (uint32_t)lo;
    *n = (uint32_t)(hi - lo + 1);
    return 1;
}

static HRESULT begin_draw(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t *first,
                          uint32_t *n)
{
    ctx->error.index_position = -1;
    ctx->error.vertex = -1;
    if (!draw->decl || draw->decl->position < 0) return (HRESULT)D3DERR_INVALIDCALL;
    uint64_t nidx = vertices_for(draw->primitive_type, draw->primitive_count);
    if (nidx == 0) return (HRESULT)D3DERR_INVALIDCALL;
    if (draw->index_size != 0 && draw->index_size != 2 && draw->index_size != 4)
        return (HRESULT)D3DERR_INVALIDCALL;
    if (!vertex_run(ctx, draw, nidx, first, n)) return (HRESULT)D3DERR_INVALIDCALL;
    if (!ctx_reserve_vertices(ctx, *n)) return (HRESULT)E_OUTOFMEMORY;
    return D3D_OK;
}

/* Primitives per chunk of a large non-indexed draw: its transformed vertices stay in cache
 * between the vertex stage and assembly. */
#define CHUNK_PRIMITIVES 1024

static void run_vertices_and_primitives(struct context *ctx, const struct d3d9emu_draw *draw,
                                        uint32_t first, uint32_t n)
{
    fetch_inputs(ctx, draw, first, n);
    process_vertices(ctx, draw->decl, n);
    draw_primitives(ctx, draw, first);
    ctx->stats.vertices += n;
}

HRESULT d3d9emu_draw(struct d3d9emu_context *c, const struct d3d9emu_draw *draw)
{
    struct context *ctx = (struct context *)c;
    uint32_t first, n;
    if (draw->primitive_count == 0) return D3D_OK;
    if (!ctx->state.target.color) return (HRESULT)D3DERR_INVALIDCALL;
    HRESULT hr = begin_draw(ctx, draw, &first, &n);
    if (hr != D3D_OK) return hr;
    derive_state(ctx, draw->decl);
    const uint32_t type = draw->primitive_type;
    if (draw->index_size == 0 && draw->primitive_count > CHUNK_PRIMITIVES && type != D3DPT_TRIANGLEFAN) {
        /* Lists split anywhere; strips at even primitives, which keeps the winding parity. */
        const uint32_t per = (uint32_t)vertices_for(type, 1) - (type == D3DPT_TRIANGLESTRIP ? 2
                             : type == D3DPT_LINESTRIP ? 1 : 0);
        struct d3d9emu_draw sub = *draw;
        for (uint32_t k = 0; k < draw->primitive_count; k += CHUNK_PRIMITIVES) {
            sub.primitive_count = draw->primitive_count - k < CHUNK_PRIMITIVES ? draw->primitive_count - k
                                                                             : CHUNK_PRIMITIVES;
            sub.first_vertex = draw->first_vertex + k * per;
            run_vertices_and_primitives(ctx, &sub, sub.first_vertex,
                                        (uint32_t)vertices_for(type, sub.primitive_count));
        }
    } else {
        run_vertices_and_primitives(ctx, draw, first, n);
    }
    ctx->stats.draws++;
    return D3D_OK;
}

HRESULT d3d9emu_process_vertices(struct d3d9emu_context *c, const struct d3d9emu_draw *draw,
                                 uint32_t count, struct d3d9emu_processed_vertex *out)
{
    struct context *ctx = (struct context *)c;
    struct d3d9emu_draw d = *draw;
    uint32_t first, n;
    d.primitive_type = D3DPT_POINTLIST;
    d.primitive_count = count;
    d.index_size = 0;
    if (count == 0) return D3D_OK;
    HRESULT hr = begin_draw(ctx, &d, &first, &n);
    if (hr != D3D_OK) return hr;
    derive_state(ctx, d.decl);
    ctx->d.nv = 8;                 /* always report the specular colour */
    fetch_inputs(ctx, &d, first, n);
    process_vertices(ctx, d.decl, n);
    for (uint32_t i = 0; i < n; i++) {
        struct pvert *p = &ctx->pv[i];
        if (!d.decl->pretransformed && p->code != 0 && p->clip[3] != 0.0) project_vertex(&ctx->d, p);
        out[i].x = (float)p->sx;
        out[i].y = (float)p->sy;
        out[i].z = p->sz;
        out[i].rhw = p->rhw;
        memcpy(out[i].diffuse, ctx->vary + (size_t)i * 8, 16);
        memcpy(out[i].specular, ctx->vary + (size_t)i * 8 + 4, 16);
    }
    return D3D_OK;
}
