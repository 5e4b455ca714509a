/* schedule.c - the thread policy: which draws are shared with the worker thread, and how.
 *
 * run_pipeline chooses a plan for each draw (draw.c has validated it and derived its
 * snapshot):
 *   - one thread: run_single, the straight walk down the stages on the caller's thread - one
 *     thread asked for, or a draw too small to share;
 *   - a small mesh (1,024+ indices, fewer than 4,096 triangles): queue_draw (queue.c)
 *     transforms it here and queues it for the worker whole, or draws it beside the worker;
 *   - a large draw: shared by rows. Both threads run run_shared: each transforms its share of
 *     the vertices and filters its share of the triangles, then both walk the survivors in
 *     order, each rasterizing the rows it owns, split at the row that gives thread 0 its
 *     learned share of the estimated cost;
 *   - few vertices but a large screen area: transformed here, rasterization shared by rows.
 * The shares follow the threads' measured busy times (rebalance); a shared solid draw returns
 * once the caller has drawn its rows (deferred), and finish_draws waits for the worker. Every
 * pixel has one writer, in primitive order, so frames are bit-identical to one thread's.
 * bench/README.md (items 10-33) has the measurements behind each rule.
 */
#include <stdlib.h>
#include "context.h"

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

/* Whether a draw runs in chunks of size primitives: large non-indexed lists and strips. */
static int chunked(const struct d3d9emu_draw *draw, uint32_t size)
{
    return draw->index_size == 0 && draw->primitive_count > size && draw->primitive_type != D3DPT_TRIANGLEFAN;
}

/* Primitives [k, k + size) of a chunked draw into sub (a copy of the draw), and their vertex
 * run. Lists split anywhere; strips at even primitives, which keeps the winding parity. */
static void draw_chunk(const struct d3d9emu_draw *draw, uint32_t k, uint32_t size, struct d3d9emu_draw *sub,
                       uint32_t *first, uint32_t *n)
{
    const uint32_t type = draw->primitive_type;
    const uint32_t per = primitive_rule(type).a;   /* vertices each further primitive adds */
    sub->primitive_count = draw->primitive_count - k < size ? draw->primitive_count - k : size;
    sub->first_vertex = draw->first_vertex + k * per;
    *first = sub->first_vertex;
    *n = (uint32_t)primitive_vertices(type, sub->primitive_count);
}

/* The pipeline on one thread over the vertex run [first, first + n): fetch, the vertex stage,
 * the primitives - the straight walk down the stages; large non-indexed draws chunk by chunk,
 * their vertices still in cache. */
static void run_single(struct raster *r, struct scratch *vs, const struct d3d9emu_draw *draw, uint32_t first,
                       uint32_t n)
{
    if (chunked(draw, CHUNK_PRIMITIVES)) {
        struct d3d9emu_draw sub = *draw;
        for (uint32_t k = 0; k < draw->primitive_count; k += CHUNK_PRIMITIVES) {
            uint32_t f, m;
            draw_chunk(draw, k, CHUNK_PRIMITIVES, &sub, &f, &m);
            run_single(r, vs, &sub, f, m);
        }
        return;
    }
    fetch_inputs(r->d, vs, draw, first, 0, n);
    process_vertices(r, vs, draw->decl, 0, n);
    draw_primitives(r, vs, draw, first);
    r->stats.vertices += n;
}

static int solid_triangles(const struct draw_state *d, const struct d3d9emu_draw *draw)
{
    const uint32_t t = draw->primitive_type;
    return d->fill == D3DFILL_SOLID &&
           (t == D3DPT_TRIANGLELIST || t == D3DPT_TRIANGLESTRIP || t == D3DPT_TRIANGLEFAN);
}

/* Room in the shared lists for a draw's (or chunk's) triangles; 0 on allocation failure. */
static int reserve_lists(struct scheduler *s, size_t triangles)
{
    if (!s->lists) s->lists = calloc(1, sizeof(*s->lists));
    struct shared_lists *L = s->lists;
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
static void note_split(struct scheduler *s, int split_y, uint64_t cost)
{
    if (s->clear_seen) {
        s->clear_seen = 0;
        s->clear_weight = 0;
    }
    if (cost > s->clear_weight) {
        s->clear_weight = cost;
        s->clear_split = split_y;
    }
}

/* The split row that gives thread 0 its raster share of the chunk's estimated cost. Both
 * threads compute it from the same integers after the barrier, so they agree. */
static int split_by_cost(const struct draw_state *d, const struct shared_lists *L, int share_raster,
                         uint64_t *cost)
{
    const int shift = cost_bin_shift(d);
    const int bins = ((d->ry1 - d->ry0 - 1) >> shift) + 1;
    uint64_t total = 0;
    for (int b = 0; b < bins; b++) total += L->cost[0][b] + L->cost[1][b];
    *cost = total;
    const uint64_t share = (uint64_t)share_raster;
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

/* The part [p0, p1) of count items thread tid takes of a phase whose share thread 0 has. */
static void thread_part(uint32_t count, int share, int tid, uint32_t *p0, uint32_t *p1)
{
    const uint32_t mid = (uint32_t)((uint64_t)count * (uint64_t)share / SHARE_UNIT);
    *p0 = tid == 0 ? 0 : mid;
    *p1 = tid == 0 ? mid : count;
}

/* Both threads draw both survivor lists, each its own rows, split where the estimated cost
 * is shared as the learned raster share says. */
static void draw_survivors(struct context *ctx, int tid)
{
    struct scheduler *s = &ctx->sched;
    struct raster *r = &ctx->raster[tid];
    struct shared_lists *L = s->lists;
    uint64_t total;
    r->split_y = split_by_cost(r->d, L, s->job.share[PHASE_RASTER], &total);
    if (tid == 0) note_split(s, r->split_y, total);
    draw_triangle_list(r, s->job.vs[0], L->list[0], L->count[0]);
    draw_triangle_list(r, s->job.vs[1], L->list[1], L->count[1]);
}

/* One chunk [first, first + n) of a draw shared by rows, as thread tid runs it: each
 * transforms its share of the vertices (split) and they meet; for solid triangles each then
 * filters its share of the triangles and they meet again; both walk the survivors (or, for
 * lines and points, every primitive) rasterizing their own rows, and meet before the vertex
 * buffers are reused - except after the last chunk of a deferred draw (last && defer), which
 * finish_draws() ends. A draw whose threads transform separate vertex ranges (private_vertices)
 * transforms and filters in one phase: one meeting fewer, and no vertex read from the other
 * core. */
static void run_chunk(struct context *ctx, int tid, const struct d3d9emu_draw *draw, uint32_t first, uint32_t n,
                      int last)
{
    struct scheduler *s = &ctx->sched;
    const struct shared_draw *job = &s->job;
    struct raster *r = &ctx->raster[tid];
    struct scratch *vs = job->vs[tid];
    struct shared_lists *L = s->lists;
    const int solid = solid_triangles(r->d, draw);
    last = last && s->defer;
    uint32_t k0, k1, p0 = 0, p1 = 0;
    if (solid) thread_part(draw->primitive_count, job->share[PHASE_FRONT], tid, &p0, &p1);
    if (job->private_vertices) {
        /* the vertices of this thread's own triangles (a vertex both halves use is
         * transformed twice, identically) */
        if (draw->index_size == 0) {
            triangle_vertices(draw, first, p0, p1, &k0, &k1);
        } else {
            k0 = job->vrange[tid][0];
            k1 = job->vrange[tid][1];
        }
    } else {
        thread_part(n, job->share[PHASE_FRONT], tid, &k0, &k1);
    }
    double t0 = now_seconds();
    if (k0 < k1) {
        fetch_inputs(r->d, vs, draw, first, k0, k1);
        process_vertices(r, vs, draw->decl, k0, k1);
    }
    if (!job->private_vertices) {
        s->busy[tid][PHASE_FRONT] += now_seconds() - t0;
        pool_barrier(s->pool);
        t0 = now_seconds();
    }
    if (solid) {
        /* each thread filters its share of the triangles (culled, off-screen, degenerate ones
         * are dropped once, not by both), then both draw the survivors in order, split at the
         * row that shares their estimated cost */
        L->count[tid] = filter_triangles(r, vs, draw, first, p0, p1, L->list[tid], L->cost[tid]);
        s->busy[tid][PHASE_FRONT] += now_seconds() - t0;
        pool_barrier(s->pool);
        t0 = now_seconds();
        draw_survivors(ctx, tid);
    } else {
        draw_primitives(r, vs, draw, first);
    }
    s->busy[tid][PHASE_RASTER] += now_seconds() - t0;
    if (!last) pool_barrier(s->pool);
    if (tid == 0) r->stats.vertices += n;
}

/* The chunks of a shared draw, as thread tid runs them (one chunk for indexed draws and fans). */
static void run_shared(struct context *ctx, int tid)
{
    const struct shared_draw *job = &ctx->sched.job;
    const struct d3d9emu_draw *draw = &job->draw;
    if (chunked(draw, THREADED_CHUNK_PRIMITIVES)) {
        struct d3d9emu_draw sub = *draw;
        for (uint32_t k = 0; k < draw->primitive_count; k += THREADED_CHUNK_PRIMITIVES) {
            uint32_t f, m;
            draw_chunk(draw, k, THREADED_CHUNK_PRIMITIVES, &sub, &f, &m);
            run_chunk(ctx, tid, &sub, f, m, draw->primitive_count - k <= THREADED_CHUNK_PRIMITIVES);
        }
    } else {
        run_chunk(ctx, tid, draw, job->first, job->n, 1);
    }
}

/* A shared draw whose vertices the caller transformed: both threads rasterize their rows. */
static void raster_only(struct context *ctx, int tid)
{
    const struct shared_draw *job = &ctx->sched.job;
    double t0 = now_seconds();
    draw_primitives(&ctx->raster[tid], job->vs[tid], &job->draw, job->first);
    ctx->sched.busy[tid][PHASE_RASTER] += now_seconds() - t0;
}

static void worker_draw(void *arg)
{
    struct context *ctx = arg;
    if (ctx->sched.job.vertices_done) raster_only(ctx, 1);
    else run_shared(ctx, 1);
}

/* The split row that gives thread 0 its raster share of the raster rectangle's rows. */
static int split_by_rows(const struct draw_state *d, int share_raster)
{
    return d->ry0 + (int)((int64_t)(d->ry1 - d->ry0) * share_raster / SHARE_UNIT);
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
    uint32_t t = ctx->dev.state.threads;
    if (t == 1) return 0;
    return t >= 2 || cpu_count() >= 2;
}

/* Bounding-box area of the transformed vertices inside the clip volume. */
static double screen_area(const struct scratch *vs, uint32_t n)
{
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (uint32_t i = 0; i < n; i++) {
        const struct pvert *p = &vs->pv[i];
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
static void choose_private_vertices(struct scheduler *s)
{
    struct shared_draw *job = &s->job;
    const struct d3d9emu_draw *draw = &job->draw;
    const uint32_t type = draw->primitive_type;
    job->private_vertices = 0;
    if (job->vertices_done || !solid_triangles(job->d, draw) ||
        (type != D3DPT_TRIANGLELIST && type != D3DPT_TRIANGLESTRIP))
        return;
    if (draw->index_size != 0) {
        const uint32_t count = draw->primitive_count;
        const uint32_t mid = (uint32_t)((uint64_t)count * (uint64_t)job->share[PHASE_FRONT] / SHARE_UNIT);
        triangle_vertices(draw, job->first, 0, mid, &job->vrange[0][0], &job->vrange[0][1]);
        triangle_vertices(draw, job->first, mid, count, &job->vrange[1][0], &job->vrange[1][1]);
        const uint64_t both = (uint64_t)(job->vrange[0][1] - job->vrange[0][0]) +
                              (job->vrange[1][1] - job->vrange[1][0]);
        if (both > (uint64_t)job->n + job->n / 8) return;
    }
    job->private_vertices = reserve_scratch(&s->worker_vs, job->n, job->d);
}

/* Start the worker on a shared draw (as thread 1); the caller continues as thread 0. The job
 * keeps a copy of the draw: a deferred draw's worker outlives the call. */
static int start_worker(struct context *ctx, struct draw_state *d, const struct d3d9emu_draw *draw,
                        uint32_t first, uint32_t n, int vertices_done)
{
    struct scheduler *s = &ctx->sched;
    if (!s->pool) s->pool = pool_new();
    if (!s->pool) return 0;
    const uint32_t prims = draw->primitive_count;
    const uint32_t chunk = draw->index_size == 0 && draw->primitive_type != D3DPT_TRIANGLEFAN
                         ? THREADED_CHUNK_PRIMITIVES : prims;
    if (!reserve_lists(s, chunk < prims ? chunk : prims)) return 0;
    struct shared_draw *job = &s->job;
    job->d = d;
    job->draw = *draw;
    job->first = first;
    job->n = n;
    job->vertices_done = vertices_done;
    /* draws of different sizes split differently well (a small one's worker starts with a
     * cold cache): each size class learns its own shares */
    _Static_assert(SIZE_CLASSES == 3, "the classes below");
    s->size_class = prims < 4096 ? 0 : prims < 32768 ? 1 : 2;
    for (int p = 0; p < PHASES; p++) {
        job->share[p] = s->learned[s->size_class][p];
        s->busy[0][p] = s->busy[1][p] = 0.0;
    }
    /* deferred when what the worker reads after the caller's return is the snapshot, the
     * scratches, the survivor lists and the draw's copy - not the caller's indices, which
     * draw_primitives reads (an index buffer may be locked and rewritten after the call) */
    s->defer = draw->index_size == 0 || (!vertices_done && solid_triangles(d, draw));
    choose_private_vertices(s);
    job->vs[0] = &ctx->vs;
    job->vs[1] = job->private_vertices ? &s->worker_vs : &ctx->vs;
    const int split_y = split_by_rows(d, job->share[PHASE_RASTER]);
    for (int t = 0; t < 2; t++) {
        raster_begin(&ctx->raster[t], d, t, 2);
        ctx->raster[t].split_y = split_y;
    }
    hold_draw_state(d);
    pool_post(s->pool, worker_draw, ctx);
    ctx->stats.threaded_draws++;
    ctx->stats.private_vertex_draws += (uint64_t)job->private_vertices;
    return 1;
}

static void join_worker(struct context *ctx)
{
    struct scheduler *s = &ctx->sched;
    const double back = now_seconds();   /* before waiting: the wait is not time away */
    pool_wait(s->pool);
    struct d3d9emu_stats *st = &ctx->stats;
    add_thread_stats(st, &ctx->raster[1].stats);
    const double *b0 = s->busy[0], *b1 = s->busy[1];
    st->busy_ns_main += (uint64_t)((b0[PHASE_FRONT] + b0[PHASE_RASTER]) * 1e9);
    st->busy_ns_worker += (uint64_t)((b1[PHASE_FRONT] + b1[PHASE_RASTER]) * 1e9);
    /* After a deferred draw the caller's thread was away (the application's own work, often
     * the next draw's Python) while the worker drew its rows: that time counts as the
     * caller's raster time, so the split learns to leave it to the worker - up to the
     * worker's own raster time (a long absence says nothing about the split). */
    double raster0 = b0[PHASE_RASTER];
    if (s->pending) {
        const double away = back - s->returned_at;
        raster0 += away < b1[PHASE_RASTER] ? away : b1[PHASE_RASTER];
        st->deferred_draws++;
    }
    int *learned = s->learned[s->size_class];
    rebalance(&learned[PHASE_FRONT], s->job.share[PHASE_FRONT], b0[PHASE_FRONT], b1[PHASE_FRONT]);
    rebalance(&learned[PHASE_RASTER], s->job.share[PHASE_RASTER], raster0, b1[PHASE_RASTER]);
    release_draw_state(s->job.d);
    ctx->raster[0].nthreads = 1;
    s->pending = s->defer = 0;
}

void finish_draws(struct context *ctx)
{
    if (ctx->sched.pending) join_worker(ctx);
    queue_finish(ctx);
}

/* The caller's thread is done with a shared draw: return now if it may be deferred. */
static void end_shared_draw(struct context *ctx)
{
    struct scheduler *s = &ctx->sched;
    if (s->defer) {
        s->pending = 1;
        s->returned_at = now_seconds();
    } else {
        join_worker(ctx);
    }
}

/* A draw whose vertices the caller has transformed into ctx->vs: its rows shared when the
 * worker can be had, else drawn here. */
static void share_raster(struct context *ctx, struct draw_state *d, const struct d3d9emu_draw *draw,
                         uint32_t first, uint32_t n, double area)
{
    if (start_worker(ctx, d, draw, first, n, 1)) {
        note_split(&ctx->sched, ctx->raster[0].split_y, (uint64_t)area);
        raster_only(ctx, 0);
        end_shared_draw(ctx);
    } else {
        draw_primitives(&ctx->raster[0], &ctx->vs, draw, first);
    }
}

/* The plan of a draw, and its run. */
static HRESULT schedule(struct context *ctx, struct draw_state *d, const struct d3d9emu_draw *draw, uint32_t first,
                        uint32_t n)
{
    struct raster *r = &ctx->raster[0];
    if (ctx->sched.pending) join_worker(ctx);     /* queued small draws may go on meanwhile */
    if (!reserve_scratch(&ctx->vs, n, d)) return (HRESULT)E_OUTOFMEMORY;
    raster_begin(r, d, 0, 1);
    const int threads = want_threads(ctx);
    const uint64_t total = primitive_vertices(draw->primitive_type, draw->primitive_count);
    /* small meshes: drawn whole, by the worker or beside it (queue.c) */
    if (threads && solid_triangles(d, draw) && total >= THREAD_MIN_VERTICES &&
        draw->primitive_count < QUEUE_MAX_PRIMITIVES) {
        double area;
        const int queued = queue_draw(ctx, d, draw, first, n, total, &area);
        if (queued == QUEUE_DONE) return D3D_OK;
        if (queued == QUEUE_LARGE) {
            /* transformed, but large on screen: after the queued draws, both threads
             * rasterize it, each its rows */
            queue_finish(ctx);
            share_raster(ctx, d, draw, first, n, area);
            return D3D_OK;
        }
    }
    queue_finish(ctx);                      /* every other draw after the queued ones */
    if (threads && total >= THREAD_MIN_VERTICES && start_worker(ctx, d, draw, first, n, 0)) {
        run_shared(ctx, 0);
        end_shared_draw(ctx);
        return D3D_OK;
    }
    if (threads && n < THREAD_MIN_VERTICES && (draw->index_size != 0 || draw->primitive_count <= CHUNK_PRIMITIVES)) {
        /* few vertices: transform them here, then share the rasterization if it is large */
        fetch_inputs(d, &ctx->vs, draw, first, 0, n);
        process_vertices(r, &ctx->vs, draw->decl, 0, n);
        ctx->stats.vertices += n;
        const double area = screen_area(&ctx->vs, n);
        if (area >= THREAD_MIN_AREA) share_raster(ctx, d, draw, first, n, area);
        else draw_primitives(r, &ctx->vs, draw, first);
        return D3D_OK;
    }
    run_single(r, &ctx->vs, draw, first, n);
    return D3D_OK;
}

/* The pipeline over the vertex run [first, first + n), on one thread or two. */
HRESULT run_pipeline(struct context *ctx, struct draw_state *d, const struct d3d9emu_draw *draw, uint32_t first,
                     uint32_t n)
{
    const HRESULT hr = schedule(ctx, d, draw, first, n);
    add_thread_stats(&ctx->stats, &ctx->raster[0].stats);
    return hr;
}

void d3d9emu_finish(struct d3d9emu_context *c)
{
    finish_draws((struct context *)c);
}

void schedule_init(struct scheduler *s)
{
    for (int c = 0; c < SIZE_CLASSES; c++)
        s->learned[c][PHASE_FRONT] = s->learned[c][PHASE_RASTER] = SHARE_UNIT / 2;
    s->clear_split = -1;
}

void schedule_free(struct context *ctx)
{
    struct scheduler *s = &ctx->sched;
    pool_free(s->pool);
    s->pool = NULL;
    queue_free(ctx);
    if (s->lists) {
        free(s->lists->list[0]);
        free(s->lists->list[1]);
        free(s->lists);
        s->lists = NULL;
    }
    free_scratch(&s->worker_vs);
}

struct rows_job {
    void (*fn)(const void *arg, int32_t y0, int32_t y1);
    const void *arg;
    int32_t y0, y1;
};

static void worker_rows(void *p)
{
    const struct rows_job *j = p;
    j->fn(j->arg, j->y0, j->y1);
}

/* The row that splits a surface operation over [y0, y1) between the threads, or -1 to run it
 * on the caller's thread alone (one thread asked for, no draw shared yet, a small area). */
static int32_t surface_split(const struct context *ctx, int32_t x0, int32_t y0, int32_t x1, int32_t y1)
{
    const struct scheduler *s = &ctx->sched;
    const int32_t split = s->clear_split;
    if (!s->pool || ctx->dev.state.threads == 1 || split < 0 ||
        (double)(x1 - x0) * (double)(y1 - y0) < THREAD_MIN_AREA)
        return -1;
    return split < y0 ? y0 : split > y1 ? y1 : split;
}

int share_rows(struct context *ctx, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
               void (*fn)(const void *arg, int32_t y0, int32_t y1), const void *arg)
{
    const int32_t s = ctx ? surface_split(ctx, x0, y0, x1, y1) : -1;
    if (s < 0) {
        fn(arg, y0, y1);
        return 0;
    }
    struct rows_job job = {fn, arg, s, y1};
    pool_post(ctx->sched.pool, worker_rows, &job);
    fn(arg, y0, s);
    pool_wait(ctx->sched.pool);
    return 1;
}

void new_frame(struct context *ctx)
{
    ctx->sched.clear_seen = 1;
}
