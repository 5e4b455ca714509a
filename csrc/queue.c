/* queue.c - small draws drawn whole, one at a time, by the worker thread beside the caller's.
 *
 * Sharing a small mesh (a D3DX sphere: 760 triangles) between the threads row by row costs
 * more than it saves: each thread filters half the triangles, both meet, both set up the
 * triangles that cross the split row, and the per-draw meetings take about a fifth of the
 * time (bench/README.md). Instead the caller's thread runs a small draw's vertex stage (it
 * must: the vertices and indices are the application's, free to change once the call
 * returns), copies the indices, and either hands the rasterization to the worker through a
 * queue of QUEUE_SLOTS jobs, which the worker draws in order, or - when the worker already
 * has a job waiting and the draw's screen box meets none of the queued ones - rasterizes it
 * itself, at once. Draws that share no pixel may be drawn in any order; the others keep
 * theirs. Each job holds the draw's snapshot (struct draw_state: derived state, target) and
 * its own vertex scratch, so the caller can go on changing state meanwhile. A mesh large on
 * screen (a box of THREAD_MIN_AREA pixels) is handed back, transformed, for both threads to
 * rasterize by rows (schedule.c).
 */
#include <stdatomic.h>
#include <stdlib.h>
#include "context.h"

#define QUEUE_SLOTS 4
_Static_assert((QUEUE_SLOTS & (QUEUE_SLOTS - 1)) == 0, "slot numbers wrap with the 32-bit counters");

struct raster_job {
    struct draw_state *d;         /* the snapshot of the draw, held until it is drawn */
    struct scratch vs;            /* the draw's transformed vertices */
    void *indices;                /* a copy of the draw's indices */
    size_t index_bytes;
    struct d3d9emu_draw draw;     /* indices pointing at the copy */
    uint32_t first;
    int x0, y0, x1, y1;           /* pixels the draw can touch: [x0, x1) x [y0, y1) */
};

struct raster_queue {
    struct raster_job *slot[QUEUE_SLOTS];
    _Atomic uint32_t head;        /* jobs queued so far (written by the caller's thread) */
    _Atomic uint32_t tail;        /* jobs the worker has drawn (written by the worker) */
    _Atomic int draining;         /* a drain job is posted or running */
};

/* The worker's job: draw queued jobs until none is left, with the worker's raster state (its
 * counters are added to the context's at queue_finish). The caller posts it whenever it queues
 * a job and no drain is posted or running (draining, taken with an exchange by both). */
static void drain(void *arg)
{
    struct context *ctx = arg;
    struct raster_queue *q = ctx->sched.queue;
    struct raster *r = &ctx->raster[1];
    for (;;) {
        const uint32_t t = atomic_load_explicit(&q->tail, memory_order_relaxed);
        if (t == atomic_load_explicit(&q->head, memory_order_acquire)) {
            atomic_store(&q->draining, 0);
            /* a job queued between the check and the store would otherwise wait for the
             * next post: look again, and keep draining unless the caller has posted anew */
            if (t == atomic_load(&q->head) || atomic_exchange(&q->draining, 1)) return;
            continue;
        }
        struct raster_job *job = q->slot[t % QUEUE_SLOTS];
        raster_begin(r, job->d, 0, 1);
        draw_primitives(r, &job->vs, &job->draw, job->first);
        release_draw_state(job->d);
        atomic_store_explicit(&q->tail, t + 1, memory_order_release);
    }
}

static struct raster_queue *get_queue(struct context *ctx)
{
    struct scheduler *s = &ctx->sched;
    if (!s->pool) s->pool = pool_new();
    if (!s->pool) return NULL;
    if (!s->queue) s->queue = calloc(1, sizeof(*s->queue));
    return s->queue;
}

static int disjoint(const struct raster_job *a, const struct raster_job *b)
{
    return a->x1 <= b->x0 || b->x1 <= a->x0 || a->y1 <= b->y0 || b->y1 <= a->y0;
}

/* The pixels a solid draw's triangles can touch, from its transformed vertices (all of them:
 * a superset); the whole raster rectangle if any vertex is outside the clip volume, where
 * clipping makes new ones. */
static void screen_box(const struct draw_state *d, uint32_t n, struct raster_job *job)
{
    int64_t x0 = INT64_MAX, y0 = INT64_MAX, x1 = INT64_MIN, y1 = INT64_MIN;
    for (uint32_t i = 0; i < n; i++) {
        const struct pvert *p = &job->vs.pv[i];
        if (p->code || !p->on_screen) {
            job->x0 = d->rx0, job->y0 = d->ry0, job->x1 = d->rx1, job->y1 = d->ry1;
            return;
        }
        x0 = p->X < x0 ? p->X : x0;
        x1 = p->X > x1 ? p->X : x1;
        y0 = p->Y < y0 ? p->Y : y0;
        y1 = p->Y > y1 ? p->Y : y1;
    }
    /* a pixel further on each side than the snapped extremes: no rounding can reach out */
    job->x0 = (int)floor_px(x0) - 1;
    job->y0 = (int)floor_px(y0) - 1;
    job->x1 = (int)floor_px(x1) + 2;
    job->y1 = (int)floor_px(y1) + 2;
}

int queue_draw(struct context *ctx, struct draw_state *d, const struct d3d9emu_draw *draw, uint32_t first,
               uint32_t n, uint64_t nidx, double *area)
{
    struct raster_queue *q = get_queue(ctx);
    if (!q) return QUEUE_NOT;
    const uint32_t h = atomic_load_explicit(&q->head, memory_order_relaxed);
    unsigned spins = 0;
    while (h - atomic_load_explicit(&q->tail, memory_order_acquire) >= QUEUE_SLOTS) spin_backoff(&spins);
    struct raster_job **slot = &q->slot[h % QUEUE_SLOTS];
    if (!*slot) *slot = calloc(1, sizeof(**slot));
    struct raster_job *job = *slot;
    if (!job || !reserve_scratch(&job->vs, n, d)) return QUEUE_NOT;
    const size_t bytes = (size_t)nidx * draw->index_size;
    if (bytes > job->index_bytes) {
        void *p = realloc(job->indices, bytes);
        if (!p) return QUEUE_NOT;
        job->indices = p;
        job->index_bytes = bytes;
    }
    /* the vertex stage, here, into the job's scratch */
    struct raster *r = &ctx->raster[0];
    fetch_inputs(d, &job->vs, draw, first, 0, n);
    process_vertices(r, &job->vs, draw->decl, 0, n);
    ctx->stats.vertices += n;
    screen_box(d, n, job);
    /* a mesh this large on screen rasterizes faster shared by rows (schedule.c): its vertices
     * become the draw's */
    const int bx0 = job->x0 > d->rx0 ? job->x0 : d->rx0, bx1 = job->x1 < d->rx1 ? job->x1 : d->rx1;
    const int by0 = job->y0 > d->ry0 ? job->y0 : d->ry0, by1 = job->y1 < d->ry1 ? job->y1 : d->ry1;
    *area = bx1 > bx0 && by1 > by0 ? (double)(bx1 - bx0) * (double)(by1 - by0) : 0.0;
    if (*area >= THREAD_MIN_AREA) {
        const struct scratch own = ctx->vs;
        ctx->vs = job->vs;
        job->vs = own;
        return QUEUE_LARGE;
    }
    /* the worker has a job waiting behind the one it draws: draw this one here, if no queued
     * draw can touch its pixels (the application's indices are still valid: this is its call) */
    const uint32_t t = atomic_load_explicit(&q->tail, memory_order_acquire);
    int here = h - t >= 2;
    for (uint32_t k = t; here && k != h; k++) here = disjoint(job, q->slot[k % QUEUE_SLOTS]);
    if (here) {
        draw_primitives(r, &job->vs, draw, first);
        ctx->stats.draws_beside_queue++;
        return QUEUE_DONE;
    }
    job->draw = *draw;
    if (bytes) {
        memcpy(job->indices, draw->indices, bytes);
        job->draw.indices = job->indices;
    }
    job->first = first;
    job->d = d;
    hold_draw_state(d);
    /* sequentially consistent, like drain's store of draining and load of head: then
     * either the drain sees this job or this exchange sees the drain gone */
    atomic_store(&q->head, h + 1);
    if (!atomic_exchange(&q->draining, 1)) pool_post(ctx->sched.pool, drain, ctx);
    ctx->stats.queued_draws++;
    return QUEUE_DONE;
}

void queue_finish(struct context *ctx)
{
    struct scheduler *s = &ctx->sched;
    struct raster_queue *q = s->queue;
    if (!q) return;
    const uint32_t h = atomic_load_explicit(&q->head, memory_order_relaxed);
    unsigned spins = 0;
    while (atomic_load_explicit(&q->tail, memory_order_acquire) != h) spin_backoff(&spins);
    pool_wait(s->pool);            /* the drain has returned: its counters are final */
    add_thread_stats(&ctx->stats, &ctx->raster[1].stats);
}

void queue_free(struct context *ctx)
{
    struct raster_queue *q = ctx->sched.queue;
    if (!q) return;
    for (int i = 0; i < QUEUE_SLOTS; i++) {
        if (!q->slot[i]) continue;
        free_scratch(&q->slot[i]->vs);
        free(q->slot[i]->indices);
        free(q->slot[i]);
    }
    free(q);
    ctx->sched.queue = NULL;
}
