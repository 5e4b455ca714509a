/* draw.c - d3d9emu_draw and d3d9emu_process_vertices: one draw through every stage.
 *
 * The index list is read once up front: every index is checked against the vertex limit
 * before any vertex is fetched (nothing outside a stream is ever read), and the range of
 * vertex numbers it names is the run of vertices that fetch and the vertex stage process.
 */
#include <stdlib.h>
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

/* The smallest and largest of indices [i0, i1) of an indexed draw, in branch-free loops that
 * vectorise. */
static void index_range(const struct d3d9emu_draw *draw, uint64_t i0, uint64_t i1, uint32_t *imin,
                        uint32_t *imax)
{
    uint32_t lo = UINT32_MAX, hi = 0;
    if (draw->index_size == 2) {
        const uint16_t *ix = draw->indices;
        for (uint64_t k = i0; k < i1; k++) {
            lo = ix[k] < lo ? ix[k] : lo;
            hi = ix[k] > hi ? ix[k] : hi;
        }
    } else {
        const uint32_t *ix = draw->indices;
        for (uint64_t k = i0; k < i1; k++) {
            lo = ix[k] < lo ? ix[k] : lo;
            hi = ix[k] > hi ? ix[k] : hi;
        }
    }
    *imin = lo;
    *imax = hi;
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
    if (!reserve_scratch(&ctx->vs, *n)) return (HRESULT)E_OUTOFMEMORY;
    return D3D_OK;
}

/* Primitives per chunk of a large non-indexed draw: its transformed vertices stay in cache
 * between the vertex stage and assembly. Threaded draws use larger chunks (fewer barriers). */
#define CHUNK_PRIMITIVES 1024
#define THREADED_CHUNK_PRIMITIVES 8192
/* A draw is worth the second thread with this many vertices, or with fewer covering
 * THREAD_MIN_AREA pixels of bounding box. */
#define THREAD_MIN_VERTICES 1024
/* Draws with fewer triangles than this (and THREAD_MIN_VERTICES indices or more) go to the
 * worker whole through queue.c instead of being shared row by row. */
#define QUEUE_MAX_PRIMITIVES 4096

static int solid_triangles(const struct context *ctx, const struct d3d9emu_draw *draw)
{
    const uint32_t t = draw->primitive_type;
    return ctx->d.fill == D3DFILL_SOLID &&
           (t == D3DPT_TRIANGLELIST || t == D3DPT_TRIANGLESTRIP || t == D3DPT_TRIANGLEFAN);
}

/* Room in the shared lists for a draw's (or chunk's) triangles; 0 on allocation failure. */
static int reserve_lists(struct context *ctx, size_t triangles)
{
    if (!ctx->lists) ctx->lists = calloc(1, sizeof(*ctx->lists));
    struct shared_lists *L = ctx->lists;
    if (!L) return 0;
    if (triangles <= L->cap) return 1;
    for (int i = 0; i < 2; i++) {
        struct survivor *p = realloc(L->list[i], triangles * sizeof(*p));
        if (!p) return 0;
        L->list[i] = p;
    }
    L->cap = triangles;
    return 1;
}

/* Remember the split of the frame's costliest shared chunk (cost in pixel units), for the
 * next Clear. */
static void note_split(struct context *ctx, uint64_t cost)
{
    if (ctx->clear_seen) {
        ctx->clear_seen = 0;
        ctx->clear_weight = 0;
    }
    if (cost > ctx->clear_weight) {
        ctx->clear_weight = cost;
        ctx->clear_split = ctx->split_y;
    }
}

/* The split row that gives thread 0 its raster share of the chunk's estimated cost. Both
 * threads compute it from the same integers after the barrier, so they agree. */
static int split_by_cost(const struct context *ctx, const struct shared_lists *L, uint64_t *cost)
{
    const struct derived *d = &ctx->d;
    const int shift = cost_bin_shift(d);
    const int bins = ((d->ry1 - d->ry0 - 1) >> shift) + 1;
    uint64_t total = 0;
    for (int b = 0; b < bins; b++) total += L->cost[0][b] + L->cost[1][b];
    *cost = total;
    const uint64_t share = (uint64_t)ctx->share[PHASE_RASTER];
    const uint64_t target = total / SHARE_UNIT * share + total % SHARE_UNIT * share / SHARE_UNIT;
    uint64_t acc = 0;
    int b = 0;
    while (b < bins) {
        const uint64_t next = acc + L->cost[0][b] + L->cost[1][b];
        if (next > target) {
            if (next - target < target - acc) b++;   /* the nearer boundary */
            break;
        }
        acc = next;
        b++;
    }
    const int y = d->ry0 + (b << shift);
    return y < d->ry1 ? y : d->ry1;
}

/* The local vertex range [lo, hi) that triangles [k0, k1) of a list or strip use (indices
 * already validated by vertex_run). */
static void triangle_vertices(const struct d3d9emu_draw *draw, uint32_t first, uint32_t k0, uint32_t k1,
                              uint32_t *lo, uint32_t *hi)
{
    *lo = *hi = 0;
    if (k0 >= k1) return;
    const int strip = draw->primitive_type == D3DPT_TRIANGLESTRIP;
    const uint64_t i0 = strip ? k0 : 3ull * k0, i1 = strip ? (uint64_t)k1 + 2 : 3ull * k1;
    if (draw->index_size == 0) {
        *lo = (uint32_t)(draw->first_vertex + i0 - first);
        *hi = (uint32_t)(draw->first_vertex + i1 - first);
        return;
    }
    uint32_t imin, imax;
    index_range(draw, i0, i1, &imin, &imax);
    *lo = (uint32_t)((int64_t)draw->base_vertex + imin - first);
    *hi = (uint32_t)((int64_t)draw->base_vertex + imax - first + 1);
}

/* The triangles [p0, p1) this thread filters in a shared solid draw. */
static void thread_triangles(const struct context *ctx, uint32_t count, uint32_t *p0, uint32_t *p1)
{
    const uint32_t mid = (uint32_t)((uint64_t)count * (uint64_t)ctx->share[PHASE_FRONT] / SHARE_UNIT);
    *p0 = ctx->tid == 0 ? 0 : mid;
    *p1 = ctx->tid == 0 ? mid : count;
}

/* Both threads draw both survivor lists, each its own rows, split where the estimated cost
 * is shared as the learned raster share says. */
static void draw_survivors(struct context *ctx)
{
    struct shared_lists *L = ctx->lists;
    uint64_t total;
    ctx->split_y = split_by_cost(ctx, L, &total);
    if (ctx->tid == 0) note_split(ctx, total);
    draw_triangle_list(ctx, L->list[0], L->count[0], &ctx->list_vs[0]);
    draw_triangle_list(ctx, L->list[1], L->count[1], &ctx->list_vs[1]);
}

/* A shared solid draw whose threads transform separate vertex ranges: each transforms the
 * vertices of its own triangles (into its own scratch; a vertex both halves use is
 * transformed twice, identically) and filters those triangles at once, while they are in
 * cache - one meeting fewer than run_chunk's, and no vertex read from the other core. */
static void run_chunk_private(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t first,
                              uint32_t n, int last)
{
    struct shared_lists *L = ctx->lists;
    uint32_t p0, p1, lo, hi;
    thread_triangles(ctx, draw->primitive_count, &p0, &p1);
    if (draw->index_size == 0) {
        triangle_vertices(draw, first, p0, p1, &lo, &hi);
    } else {
        lo = ctx->vrange[ctx->tid][0];
        hi = ctx->vrange[ctx->tid][1];
    }
    double t0 = now_seconds();
    if (lo < hi) {
        fetch_inputs(ctx, draw, first, lo, hi);
        process_vertices(ctx, draw->decl, lo, hi);
    }
    L->count[ctx->tid] = filter_triangles(ctx, draw, first, p0, p1, L->list[ctx->tid], L->cost[ctx->tid]);
    ctx->busy[PHASE_FRONT] += now_seconds() - t0;
    pool_barrier(ctx->pool);
    t0 = now_seconds();
    draw_survivors(ctx);
    ctx->busy[PHASE_RASTER] += now_seconds() - t0;
    if (!last) pool_barrier(ctx->pool);
    if (ctx->tid == 0) ctx->stats.vertices += n;
}

/* One run of vertices [first, first + n) and its primitives. With two threads (and no private
 * vertex ranges, run_chunk_private) each transforms its share of the vertices (split) and they
 * meet; for solid triangles each then filters its share of the triangles and they meet again;
 * both walk the survivors (or, for lines and points, every primitive) rasterizing their own
 * rows, and meet before the vertex buffers are reused - except after the last chunk of a
 * deferred draw (last && ctx->defer), which finish_draws() ends. */
static void run_chunk(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t first, uint32_t n,
                      int split, int last)
{
    const int threaded = ctx->nthreads == 2;
    last = last && ctx->defer;
    if (threaded && split && ctx->private_vertices) {
        run_chunk_private(ctx, draw, first, n, last);
        return;
    }
    uint32_t k0 = 0, k1 = n;
    if (split && threaded) {
        uint32_t mid = (uint32_t)((uint64_t)n * (uint64_t)ctx->share[PHASE_FRONT] / SHARE_UNIT);
        k0 = ctx->tid == 0 ? 0 : mid;
        k1 = ctx->tid == 0 ? mid : n;
    }
    double t0 = threaded ? now_seconds() : 0.0;
    fetch_inputs(ctx, draw, first, k0, k1);
    process_vertices(ctx, draw->decl, k0, k1);
    if (threaded && split) {
        ctx->busy[PHASE_FRONT] += now_seconds() - t0;
        pool_barrier(ctx->pool);
        t0 = now_seconds();
    }
    if (threaded && solid_triangles(ctx, draw)) {
        /* each thread filters its share of the triangles (culled, off-screen, degenerate ones
         * are dropped once, not by both), then both draw the survivors in order, split at the
         * row that shares their estimated cost */
        struct shared_lists *L = ctx->lists;
        uint32_t p0, p1;
        thread_triangles(ctx, draw->primitive_count, &p0, &p1);
        L->count[ctx->tid] = filter_triangles(ctx, draw, first, p0, p1, L->list[ctx->tid],
                                              L->cost[ctx->tid]);
        ctx->busy[PHASE_FRONT] += now_seconds() - t0;
        pool_barrier(ctx->pool);
        t0 = now_seconds();
        draw_survivors(ctx);
    } else {
        draw_primitives(ctx, draw, first);
    }
    if (threaded) {
        ctx->busy[PHASE_RASTER] += now_seconds() - t0;
        if (!last) pool_barrier(ctx->pool);
    }
    if (ctx->tid == 0) ctx->stats.vertices += n;
}

/* The chunks of a draw (one chunk for indexed draws, fans and small draws). */
static void run_draw(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t first, uint32_t n,
                     int split)
{
    const uint32_t type = draw->primitive_type;
    const uint32_t chunk = ctx->nthreads == 2 ? THREADED_CHUNK_PRIMITIVES : CHUNK_PRIMITIVES;
    if (draw->index_size == 0 && draw->primitive_count > chunk && type != D3DPT_TRIANGLEFAN) {
        /* Lists split anywhere; strips at even primitives, which keeps the winding parity. */
        const uint32_t per = (uint32_t)vertices_for(type, 1) - (type == D3DPT_TRIANGLESTRIP ? 2
                             : type == D3DPT_LINESTRIP ? 1 : 0);
        struct d3d9emu_draw sub = *draw;
        for (uint32_t k = 0; k < draw->primitive_count; k += chunk) {
            sub.primitive_count = draw->primitive_count - k < chunk ? draw->primitive_count - k : chunk;
            sub.first_vertex = draw->first_vertex + k * per;
            run_chunk(ctx, &sub, sub.first_vertex, (uint32_t)vertices_for(type, sub.primitive_count), split,
                      draw->primitive_count - k <= chunk);
        }
    } else {
        run_chunk(ctx, draw, first, n, split, 1);
    }
}

static void raster_only(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t first)
{
    double t0 = now_seconds();
    draw_primitives(ctx, draw, first);
    ctx->busy[PHASE_RASTER] += now_seconds() - t0;
}

static void worker_draw(void *arg)
{
    struct thread_job *job = arg;
    if (job->vertices_done) {
        raster_only(job->ctx, job->draw, job->first);
        return;
    }
    run_draw(job->ctx, job->draw, job->first, job->n, job->split);
}

/* The split row that gives thread 0 its raster share of the raster rectangle's rows. */
static void split_by_rows(struct context *ctx)
{
    const struct derived *d = &ctx->d;
    ctx->split_y = d->ry0 + (int)((int64_t)(d->ry1 - d->ry0) * ctx->share[PHASE_RASTER] / SHARE_UNIT);
}

/* After a shared draw: move each phase's work toward the thread that got through its share
 * faster (the two cores of a shared machine rarely run at the same speed, and the raster
 * split's cost estimate is rough). */
static void rebalance(int *learned, int used, double busy0, double busy1)
{
    /* very short phases say more about scheduling noise than about the threads' speeds */
    if (busy0 <= 0.0 || busy1 <= 0.0 || busy0 + busy1 < 20e-6) return;
    double s0 = used, s1 = SHARE_UNIT - s0;
    double r0 = s0 / busy0, r1 = s1 / busy1;          /* share units per second */
    double target = SHARE_UNIT * r0 / (r0 + r1);
    /* long draws measure the speeds best: move further after them */
    double t = busy0 + busy1, step = t / (t + 2e-3);
    step = step < 0.1 ? 0.1 : step > 0.5 ? 0.5 : step;
    int next = (int)floor(s0 + step * (target - s0) + 0.5);
    if (next < SHARE_UNIT / 8) next = SHARE_UNIT / 8;
    if (next > SHARE_UNIT - SHARE_UNIT / 8) next = SHARE_UNIT - SHARE_UNIT / 8;
    *learned = next;
}

static int want_threads(const struct context *ctx)
{
    uint32_t t = ctx->state.threads;
    if (t == 1) return 0;
    return t >= 2 || cpu_count() >= 2;
}

/* Bounding-box area of the transformed vertices inside the clip volume. */
static double screen_area(const struct context *ctx, uint32_t n)
{
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (uint32_t i = 0; i < n; i++) {
        const struct pvert *p = &ctx->vs.pv[i];
        if (p->code) continue;
        if (p->sx < x0) x0 = p->sx;
        if (p->sx > x1) x1 = p->sx;
        if (p->sy < y0) y0 = p->sy;
        if (p->sy > y1) y1 = p->sy;
    }
    return x1 > x0 && y1 > y0 ? (x1 - x0) * (y1 - y0) : 0.0;
}

/* Whether the threads of this shared draw transform separate vertex ranges: for triangle
 * lists and strips, when the two halves' triangles use vertex ranges that overlap by at
 * most an eighth of the vertices (meshes whose index order follows their vertex order: grids,
 * D3DX shapes, whose halves share one or two rings, 4-10 % of a 20x20 sphere's vertices;
 * non-indexed draws always), and the worker's scratch can be had. */
static void choose_private_vertices(struct context *ctx, const struct thread_job *job)
{
    const struct d3d9emu_draw *draw = job->draw;
    const uint32_t type = draw->primitive_type;
    ctx->private_vertices = 0;
    if (!job->split || job->vertices_done || !solid_triangles(ctx, draw) ||
        (type != D3DPT_TRIANGLELIST && type != D3DPT_TRIANGLESTRIP))
        return;
    if (draw->index_size != 0) {
        const uint32_t count = draw->primitive_count;
        const uint32_t mid = (uint32_t)((uint64_t)count * (uint64_t)ctx->share[PHASE_FRONT] / SHARE_UNIT);
        triangle_vertices(draw, job->first, 0, mid, &ctx->vrange[0][0], &ctx->vrange[0][1]);
        triangle_vertices(draw, job->first, mid, count, &ctx->vrange[1][0], &ctx->vrange[1][1]);
        const uint64_t both = (uint64_t)(ctx->vrange[0][1] - ctx->vrange[0][0]) +
                              (ctx->vrange[1][1] - ctx->vrange[1][0]);
        if (both > (uint64_t)job->n + job->n / 8) return;
    }
    ctx->private_vertices = reserve_scratch(&ctx->worker_vs, job->n);
}

/* Start the worker on a copy of the context (tid 1); the caller continues as tid 0. The job
 * and its draw are copied into the context: a deferred draw's worker outlives the call. */
static int start_worker(struct context *ctx, const struct thread_job *proto)
{
    if (!ctx->pool) ctx->pool = pool_new();
    if (!ctx->worker) ctx->worker = malloc(sizeof(*ctx->worker));
    if (!ctx->pool || !ctx->worker) return 0;
    ctx->job_draw = *proto->draw;
    ctx->job = *proto;
    ctx->job.draw = &ctx->job_draw;
    struct thread_job *job = &ctx->job;
    const uint32_t chunk = job->draw->index_size == 0 && job->draw->primitive_type != D3DPT_TRIANGLEFAN
                         ? THREADED_CHUNK_PRIMITIVES : job->draw->primitive_count;
    if (!reserve_lists(ctx, chunk < job->draw->primitive_count ? chunk : job->draw->primitive_count)) return 0;
    /* draws of different sizes split differently well (a small one's worker starts with a
     * cold cache): each size class learns its own shares */
    const uint32_t prims = job->draw->primitive_count;
    ctx->size_class = prims < 4096 ? 0 : prims < 32768 ? 1 : 2;
    ctx->share[PHASE_FRONT] = ctx->learned[ctx->size_class][PHASE_FRONT];
    ctx->share[PHASE_RASTER] = ctx->learned[ctx->size_class][PHASE_RASTER];
    split_by_rows(ctx);
    ctx->busy[PHASE_FRONT] = ctx->busy[PHASE_RASTER] = 0.0;
    ctx->tid = 0;
    /* deferred when what the worker reads after the caller's return is its context copy, the
     * scratches, the survivor lists and the draw's copy - not the caller's indices, which
     * draw_primitives reads (an index buffer may be locked and rewritten after the call) */
    ctx->defer = job->draw->index_size == 0 ||
                 (job->split && !job->vertices_done && solid_triangles(ctx, job->draw));
    choose_private_vertices(ctx, job);
    ctx->list_vs[0] = ctx->vs;
    ctx->list_vs[1] = ctx->private_vertices ? ctx->worker_vs : ctx->vs;
    memcpy(ctx->worker, ctx, sizeof(*ctx));
    ctx->worker->vs = ctx->list_vs[1];
    ctx->worker->tid = 1;
    ctx->worker->nthreads = 2;
    memset(&ctx->worker->stats, 0, sizeof(ctx->worker->stats));
    ctx->tid = 0;
    ctx->nthreads = 2;
    job->ctx = ctx->worker;
    pool_post(ctx->pool, worker_draw, job);
    ctx->stats.threaded_draws++;
    ctx->stats.private_vertex_draws += (uint64_t)ctx->private_vertices;
    return 1;
}

static void join_worker(struct context *ctx)
{
    const double back = now_seconds();   /* before waiting: the wait is not time away */
    pool_wait(ctx->pool);
    struct d3d9emu_stats *s = &ctx->stats;
    add_thread_stats(s, &ctx->worker->stats);
    const struct context *wk = ctx->worker;
    s->busy_ns_main += (uint64_t)((ctx->busy[PHASE_FRONT] + ctx->busy[PHASE_RASTER]) * 1e9);
    s->busy_ns_worker += (uint64_t)((wk->busy[PHASE_FRONT] + wk->busy[PHASE_RASTER]) * 1e9);
    /* After a deferred draw the caller's thread was away (the application's own work, often
     * the next draw's Python) while the worker drew its rows: that time counts as the
     * caller's raster time, so the split learns to leave it to the worker - up to the
     * worker's own raster time (a long absence says nothing about the split). */
    double raster0 = ctx->busy[PHASE_RASTER];
    if (ctx->pending) {
        const double away = back - ctx->returned_at;
        raster0 += away < wk->busy[PHASE_RASTER] ? away : wk->busy[PHASE_RASTER];
        s->deferred_draws++;
    }
    rebalance(&ctx->learned[ctx->size_class][PHASE_FRONT], ctx->share[PHASE_FRONT], ctx->busy[PHASE_FRONT],
              wk->busy[PHASE_FRONT]);
    rebalance(&ctx->learned[ctx->size_class][PHASE_RASTER], ctx->share[PHASE_RASTER], raster0,
              wk->busy[PHASE_RASTER]);
    ctx->nthreads = 1;
    ctx->tid = 0;
    ctx->pending = ctx->defer = 0;
}

void finish_draws(struct context *ctx)
{
    if (ctx->pending) join_worker(ctx);
    queue_finish(ctx);
}

/* The caller's thread is done with a shared draw: return now if it may be deferred. */
static void end_shared_draw(struct context *ctx)
{
    if (ctx->defer) {
        ctx->pending = 1;
        ctx->returned_at = now_seconds();
    } else {
        join_worker(ctx);
    }
}

void d3d9emu_finish(struct d3d9emu_context *c)
{
    finish_draws((struct context *)c);
}

HRESULT d3d9emu_draw(struct d3d9emu_context *c, const struct d3d9emu_draw *draw)
{
    struct context *ctx = (struct context *)c;
    uint32_t first, n;
    if (draw->primitive_count == 0) return D3D_OK;
    if (ctx->pending) join_worker(ctx);     /* queued small draws may go on meanwhile */
    if (!ctx->state.target.color) return (HRESULT)D3DERR_INVALIDCALL;
    HRESULT hr = begin_draw(ctx, draw, &first, &n);
    if (hr != D3D_OK) return hr;
    derive_state(ctx, draw->decl);
    ctx->stats.draws++;
    const int threads = want_threads(ctx);
    uint64_t total = vertices_for(draw->primitive_type, draw->primitive_count);
    struct thread_job job = {NULL, draw, first, n, 1, 0};
    /* small meshes: drawn whole, by the worker or beside it (queue.c) */
    if (threads && solid_triangles(ctx, draw) && total >= THREAD_MIN_VERTICES &&
        draw->primitive_count < QUEUE_MAX_PRIMITIVES) {
        double area;
        const int queued = queue_draw(ctx, draw, first, n, total, &area);
        if (queued == QUEUE_DONE) return D3D_OK;
        if (queued == QUEUE_LARGE) {
            /* transformed, but large on screen: after the queued draws, both threads
             * rasterize it, each its rows */
            queue_finish(ctx);
            job.vertices_done = 1;
            if (start_worker(ctx, &job)) {
                note_split(ctx, (uint64_t)area);
                raster_only(ctx, draw, first);
                end_shared_draw(ctx);
            } else {
                draw_primitives(ctx, draw, first);
            }
            return D3D_OK;
        }
    }
    queue_finish(ctx);                      /* every other draw after the queued ones */
    if (threads && total >= THREAD_MIN_VERTICES && start_worker(ctx, &job)) {
        run_draw(ctx, draw, first, n, 1);
        end_shared_draw(ctx);
        return D3D_OK;
    }
    if (threads && n < THREAD_MIN_VERTICES && (draw->index_size != 0 || draw->primitive_count <= CHUNK_PRIMITIVES)) {
        /* few vertices: transform them here, then share the rasterization if it is large */
        fetch_inputs(ctx, draw, first, 0, n);
        process_vertices(ctx, draw->decl, 0, n);
        ctx->stats.vertices += n;
        const double area = screen_area(ctx, n);
        if (area >= THREAD_MIN_AREA) {
            job.vertices_done = 1;
            if (start_worker(ctx, &job)) {
                note_split(ctx, (uint64_t)area);
                raster_only(ctx, draw, first);
                end_shared_draw(ctx);
                return D3D_OK;
            }
        }
        draw_primitives(ctx, draw, first);
        return D3D_OK;
    }
    run_draw(ctx, draw, first, n, 0);
    return D3D_OK;
}

HRESULT d3d9emu_process_vertices(struct d3d9emu_context *c, const struct d3d9emu_draw *draw,
                                 uint32_t count, struct d3d9emu_processed_vertex *out)
{
    struct context *ctx = (struct context *)c;
    struct d3d9emu_draw d = *draw;
    uint32_t first, n;
    finish_draws(ctx);
    d.primitive_type = D3DPT_POINTLIST;
    d.primitive_count = count;
    d.index_size = 0;
    if (count == 0) return D3D_OK;
    HRESULT hr = begin_draw(ctx, &d, &first, &n);
    if (hr != D3D_OK) return hr;
    derive_state(ctx, d.decl);
    ctx->d.nv = 8;                 /* always report the specular colour, apart */
    ctx->d.fold_specular = 0;
    ctx->d.phong = 0;              /* the lit colours, even when drawing would light per pixel */
    fetch_inputs(ctx, &d, first, 0, n);
    process_vertices(ctx, d.decl, 0, n);
    for (uint32_t i = 0; i < n; i++) {
        struct pvert *p = &ctx->vs.pv[i];
        /* vertices outside the clip volume were not projected by the vertex stage; at w = 0
         * the division gives inf or NaN, which is what x / w is there */
        if (!d.decl->pretransformed && p->code != 0) project_vertex(&ctx->d, p);
        out[i].x = (float)p->sx;
        out[i].y = (float)p->sy;
        out[i].z = p->sz;
        out[i].rhw = p->rhw;
        memcpy(out[i].diffuse, ctx->vs.vary + (size_t)i * 8, 16);
        memcpy(out[i].specular, ctx->vs.vary + (size_t)i * 8 + 4, 16);
    }
    return D3D_OK;
}
