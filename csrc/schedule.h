/* schedule.h - the thread policy: when a draw is shared with the worker thread, how, and the
 * worker itself (threads.c, queue.c). Not for the stage files, which see only owns_row().
 *
 * Small meshes go to the worker whole, through a queue (queue.c), or are drawn by the caller
 * beside it. Large draws are shared by rows: both threads run the same phases - each transforms
 * its share of the vertices and filters its share of the triangles, then both walk the
 * survivors in order, each drawing only the rows it owns (thread 0 those above a split row
 * chosen from the triangles' estimated cost and the threads' measured speeds). A pixel is
 * therefore written by one thread, in primitive order, and frames are bit-identical to one
 * thread's. Most shared draws return once the caller has drawn its rows; finish_draws waits
 * for the worker.
 */
#ifndef D3D9EMU_SCHEDULE_H
#define D3D9EMU_SCHEDULE_H
#include "internal.h"

struct context;

/* threads.c: one worker thread beside the caller's */
struct pool;
struct pool *pool_new(void);
void pool_free(struct pool *pool);
void pool_post(struct pool *pool, void (*fn)(void *arg), void *arg);
void pool_wait(struct pool *pool);
void spin_backoff(unsigned *spins);   /* one step of a wait loop: pause, later yield */
void pool_barrier(struct pool *pool);
int cpu_count(void);
double now_seconds(void);

#define SHARE_UNIT 64
/* The phases of a shared draw: vertices and triangle filtering; rasterization. */
enum { PHASE_FRONT, PHASE_RASTER, PHASES };
/* Draws are sized into classes that learn their shares apart (a small one's worker starts with
 * a cold cache). */
#define SIZE_CLASSES 3
/* Draws (or fills) covering this many pixels are worth the second thread (a full-screen quad). */
#define THREAD_MIN_AREA 65536.0

/* The survivors of a shared solid draw's first part, one list per thread. */
struct shared_lists {
    struct survivor *list[2];
    uint32_t count[2];
    size_t cap;                   /* triangles each list has room for */
    /* each thread's estimate of its survivors' raster cost (pixel units) per bin of rows */
    uint64_t cost[2][COST_BINS];
};

/* A draw shared by rows: what both threads run (a copy of the draw, since a deferred one
 * outlives the call). */
struct shared_draw {
    struct draw_state *d;         /* its snapshot, held until the worker is joined */
    struct d3d9emu_draw draw;
    uint32_t first, n;            /* the vertex run */
    int vertices_done;            /* the caller transformed them all: both only rasterize */
    /* the threads transform separate vertex ranges, each into its own scratch (see
     * choose_private_vertices); vrange: [lo, hi) per thread, indexed draws */
    int private_vertices;
    uint32_t vrange[2][2];
    struct scratch *vs[2];        /* the vertices thread t transforms, and its survivors use */
    int share[PHASES];            /* 64ths of each phase thread 0 takes in this draw */
};

struct scheduler {
    struct pool *pool;            /* the worker thread, started on the first threaded draw */
    struct raster_queue *queue;   /* small draws for the worker (queue.c), made on first use */
    struct shared_lists *lists;
    struct scratch worker_vs;     /* the worker's vertices in private-vertex draws */
    struct shared_draw job;
    int learned[SIZE_CLASSES][PHASES];   /* the shares learned per size class */
    int size_class;
    double busy[2][PHASES];       /* seconds each thread worked in each phase of the draw */
    /* the split row of the costliest shared chunk since the frame's Clear, which the next
     * Clear and read-back use (-1: none yet); clear_seen restarts the search at the next draw */
    int clear_split, clear_seen;
    uint64_t clear_weight;
    /* A shared solid draw returns once the caller's thread has drawn its rows (defer); the
     * worker finishes its own meanwhile (pending) */
    int defer, pending;
    double returned_at;           /* when the caller's thread returned from the pending draw */
};

void schedule_init(struct scheduler *s);
void schedule_free(struct context *ctx);
/* Run the pipeline over the vertex run [first, first + n) of a validated draw whose snapshot is
 * d: on this thread or shared with the worker. */
HRESULT run_pipeline(struct context *ctx, struct draw_state *d, const struct d3d9emu_draw *draw, uint32_t first,
                     uint32_t n);
/* Wait for the worker's part of earlier draws: every entry point that touches a surface, the
 * scratch or the counters calls it first. */
void finish_draws(struct context *ctx);

/* A surface operation over rows [y0, y1) of the rectangle [x0, x1) x [y0, y1): fn(arg, a, b)
 * does rows [a, b). Large ones are shared with the worker at the split row of the frame's
 * costliest shared draw, so each thread touches the rows it drew (or will draw) and has in its
 * cache; returns 1 when shared. ctx may be NULL (one thread). */
int share_rows(struct context *ctx, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
               void (*fn)(const void *arg, int32_t y0, int32_t y1), const void *arg);
/* A Clear: the next shared draw starts the search for the frame's costliest split anew. */
void new_frame(struct context *ctx);

/* Move the pipeline counters a thread gathered in its raster state into the context's (vertices
 * too: a thread that transformed vertices counted them): the caller's at the end of each draw,
 * the worker's once it is known to be idle. */
static inline void add_thread_stats(struct d3d9emu_stats *s, struct d3d9emu_stats *w)
{
    s->vertices += w->vertices;
    s->triangles += w->triangles;
    s->triangles_clipped += w->triangles_clipped;
    s->triangles_rasterized += w->triangles_rasterized;
    s->fragments += w->fragments;
    s->fast_spans += w->fast_spans;
    s->generic_spans += w->generic_spans;
    s->shaded_vertices += w->shaded_vertices;
    s->shaded_fragments += w->shaded_fragments;
    s->shader_blocks += w->shader_blocks;
    memset(w, 0, sizeof(*w));
}

/* queue.c: queue_draw transforms a small solid draw's vertices and queues or rasterizes it
 * (QUEUE_DONE); or leaves them in ctx->vs for the rows to be shared (QUEUE_LARGE, *area its
 * screen box's); QUEUE_NOT: out of memory, nothing done. */
enum { QUEUE_NOT, QUEUE_DONE, QUEUE_LARGE };
int queue_draw(struct context *ctx, struct draw_state *d, const struct d3d9emu_draw *draw, uint32_t first,
               uint32_t n, uint64_t nidx, double *area);
void queue_finish(struct context *ctx);
void queue_free(struct context *ctx);

#endif
