/* internal.h - structures shared by the pipeline stages; not seen by Python.
 *
 * A draw runs: fetch (fetch.c) -> transform & light (vertex.c, light.c) -> assemble, clip,
 * cull (clip.c) -> setup and row traversal (setup.c) -> fragment batches (fragment.c), with
 * lines and points in lines.c. Everything a stage needs is reached through the context
 * pointer; there is no global state.
 */
#ifndef D3D9EMU_INTERNAL_H
#define D3D9EMU_INTERNAL_H
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include "d3d9emu.h"

/* The AVX-512 loops (fragment.c, light.c) and their portable C twins: chosen at build time by
 * the compiler's target (-march=native), at run time by D3D9EMU_OPT_NO_SIMD. */
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512DQ__) && defined(__FMA__)
#include <immintrin.h>
#define HAVE_AVX512 1
#else
#define HAVE_AVX512 0
#endif

#define SUBPIX (1 << D3D9EMU_SUBPIXEL_BITS)   /* fixed-point units per pixel */
#define HALF_SUBPIX (SUBPIX / 2)
#define BATCH 64                               /* fragments per batch */
#define MAXV D3D9EMU_MAX_VARYINGS

/* Varying slots: diffuse rgba, then specular rgba when the draw needs it, then extras. */
#define VARY_DIFFUSE 0
#define VARY_SPECULAR 4

/* Clip-code bits: which plane of the clip volume a vertex is outside of. The w plane comes
 * first: a cut made at tiny w must still be bounded by the guard-band planes that follow. */
#define CLIP_W 0x01       /* w below the smallest positive w */
#define CLIP_NEAR 0x02    /* z < 0 */
#define CLIP_FAR 0x04     /* z > w */
#define CLIP_LEFT 0x08    /* beyond the guard band, x */
#define CLIP_RIGHT 0x10
#define CLIP_BOTTOM 0x20  /* beyond the guard band, y */
#define CLIP_TOP 0x40
#define CLIP_PLANES 7
#define CLIP_INVALID 0x80 /* NaN or infinite: primitives using it are dropped */

#define W_EPSILON 1e-300

/* A transformed vertex. sx, sy, sz, rhw are valid when code == 0; X, Y are sx, sy snapped
 * to the subpixel grid (snap_vertex) when on_screen, done once per vertex rather than once
 * per triangle that uses it. */
struct pvert {
    /* what culling and setup read first, together in the record's first 32 bytes */
    int64_t X, Y;
    uint32_t code;
    int on_screen;
    float sz, rhw;
    double sx, sy;
    double clip[4];
    float psize;
};

/* Inputs decoded from the streams, one float4 per vertex and input. */
struct fetched {
    float (*pos)[4];
    float (*normal)[4];
    float (*color0)[4];
    float (*color1)[4];
    float *psize;
};

/* Depth formats by storage class. */
enum depth_class { DEPTH_NONE, DEPTH_16, DEPTH_24, DEPTH_32, DEPTH_32F };

/* What the fragment stage does, derived from the render states at each draw. */
struct frag_state {
    int ztest, zwrite, zfunc;
    int dclass;
    double zscale;              /* 2^bits - 1 of the depth format */
    int alphatest, alphafunc, alpharef;
    int blend, sep_alpha;
    int srcblend, destblend, blendop;
    int srcblend_a, destblend_a, blendop_a;
    float blendfactor[4];
    uint32_t writemask;         /* D3DCOLORWRITEENABLE_* bits */
    uint32_t keep_mask;         /* bits of the destination pixel the colour mask preserves */
    int dest_has_alpha;
    int flat;
    int specular;               /* add the specular varying */
};

/* A light prepared for one draw, in camera space. */
struct prepared_light {
    int type;
    float diffuse[4], specular[4], ambient[4];
    float pos[3];      /* point, spot */
    float dir[3];      /* unit; directional: toward the light; spot: the spot axis */
    float range, falloff, att0, att1, att2;
    float cos_theta, cos_phi;   /* of the half angles */
};

enum { MAT_DIFFUSE, MAT_AMBIENT, MAT_SPECULAR, MAT_EMISSIVE };

/* Everything the lighting equation reads, prepared once per draw (light.c). */
struct lighting {
    int nl;
    struct prepared_light lights[D3D9EMU_MAX_LIGHTS];
    int has_normal, normalize, specular, local_viewer;
    float power;
    float ga[4];                 /* D3DRS_AMBIENT */
    float material[4][4];        /* MAT_* colours of the D3DMATERIAL9 */
    int source[4];               /* per MAT_*: 0 the material, 1 vertex colour 0, 2 colour 1 */
    int uses_color[2];
};

/* Varyings of D3DSHADE_PHONG: camera-space position, normal and its length, then the vertex
 * colours the material sources read (at derived.phong_c0 / phong_c1, or -1). */
#define PHONG_V 0
#define PHONG_N 3
#define PHONG_NLEN 6
#define PHONG_COLORS 7

/* Derived per draw. */
struct derived {
    double wvp[4][4];
    float wv[4][4];
    float normal_matrix[3][3];
    double vx, vy, vw, vh;       /* viewport */
    float minz, maxz;
    double gb_xlo, gb_xhi, gb_ylo, gb_yhi;   /* guard band in NDC */
    int rx0, ry0, rx1, ry1;      /* raster rectangle, half-open */
    int nv;                      /* varyings per vertex */
    int lit;
    int phong;                   /* per-pixel lighting (D3DSHADE_PHONG with lighting on) */
    /* SPECULARENABLE without Phong: the vertex stage adds the specular rgb to the diffuse
     * (vertex.c), so the rasterizer interpolates 4 varyings, not 8 */
    int fold_specular;
    int phong_c0, phong_c1;
    struct lighting lighting;
    int cull;                    /* D3DCULL_* */
    int fill;                    /* D3DFILL_* */
    int last_pixel;
    float point_size, point_min, point_max;
    struct frag_state fs;
};

/* Plane equation walker for one edge: for each row, the bound floor(n / d) on x. */
struct edge {
    int kind;                    /* EDGE_UPPER: x <= q; EDGE_LOWER: x >= q; EDGE_FLAT: row test */
    int64_t q, r, d, qs, rs;     /* quotient, remainder, divisor, steps per row */
    int64_t n, dn;               /* EDGE_FLAT: row covered while n >= 0 */
};
enum { EDGE_UPPER, EDGE_LOWER, EDGE_FLAT };

/* A triangle ready for traversal. Interpolation is anchored at the first column col0 of its
 * bounding box: setup.c walks the row values (at (col0, y)) down the rows, so a pixel's value
 * depends only on its position, never on where a span (or a thread's share of rows) starts. */
#define Z_FRAC 24     /* fraction bits of the fixed-point depth walk */
struct tri {
    struct edge e[3];
    int y0, y1;                  /* rows to visit, inclusive */
    int col0;
    int persp;                   /* 0 when 1/w is the same at the three vertices */
    /* depth: in [0, 1] units (double), and for unorm formats a 64-bit fixed-point walk
     * Z(x, y) = Z + dZx (x - col0) when zint (always, but for degenerate slivers) */
    double rz, dzdx, dzdy;
    int zint;
    int64_t Z, dZx, dZy, zmax;
    double riw, diwdy;
    float diwdx;
    double rv[MAXV], dady[MAXV];  /* varyings (times 1/w when persp) at (col0, y) */
    float dadx[MAXV];
    float flat[4];               /* provoking-vertex colour for D3DSHADE_FLAT */
};

struct context;
typedef void (*span_fn)(struct context *ctx, const struct tri *t, int y, int xl, int xr);
/* Rasterize a whole triangle whose unclipped bounding box is within 16 x 16 pixels; X, Y are
 * its snapped vertices in clockwise order. */
typedef void (*small_fn)(struct context *ctx, const struct tri *t, const int64_t X[3],
                         const int64_t Y[3], int row0, int row1);

/* Vertex scratch, grown on demand: fetched inputs, transformed vertices, their varyings. */
struct scratch {
    struct pvert *pv;
    float *vary;
    struct fetched in;
    void *in_block;
    size_t cap;
};

struct context;
struct raster_queue;
/* A shared draw as the worker thread sees it (draw.c). */
struct thread_job {
    struct context *ctx;           /* the worker's copy */
    const struct d3d9emu_draw *draw;
    uint32_t first, n;
    int split, vertices_done;
};

struct context {
    struct d3d9emu_state state;
    struct d3d9emu_stats stats;
    struct d3d9emu_error error;
    struct derived d;
    /* raster ownership: thread 0 draws the rows above split_y, thread 1 the rest. Any fixed
     * split gives the same pixels (each has one writer, in primitive order); it is chosen
     * per chunk from the triangles' estimated cost (one boundary: few triangles are set up
     * by both threads) and the threads' measured speeds. */
    int tid, nthreads;
    int split_y;
    int share[2];                 /* 64ths of each phase's work thread 0 takes in this draw */
    int learned[3][2];            /* the shares learned per size class of draw */
    int size_class;
    /* the split row of the costliest shared chunk since the frame's Clear, which the next
     * Clear uses (-1: none yet); clear_seen restarts the search at the next draw */
    int clear_split, clear_seen;
    uint64_t clear_weight;
    double busy[2];               /* seconds this thread worked in each phase of the draw */
    struct pool *pool;            /* the worker thread, started on the first threaded draw */
    struct shared_lists *lists;   /* survivors of threaded solid draws, one list per thread */
    struct context *worker;       /* the worker's copy of this context during a draw */
    /* what d was derived from (derive_state recomputes only what changed) */
    struct d3d9emu_state last;
    const struct d3d9emu_vdecl *last_decl;
    int cached, lighting_fresh;
    span_fn span;
    small_fn small;               /* NULL when no small-triangle path applies */
    struct scratch vs;            /* the vertices of the current draw */
    /* Shared draws whose threads transform separate vertex ranges (private_vertices, see
     * draw.c): the worker's scratch (owned by the caller's context, lent to the worker's
     * copy), and per survivor list the scratch its vertex indices refer to. */
    struct scratch worker_vs;
    struct scratch list_vs[2];
    int private_vertices;
    uint32_t vrange[2][2];        /* [lo, hi) local vertex range per thread, indexed draws */
    /* A shared solid draw returns once the caller's thread has drawn its rows; the worker
     * finishes its own rows meanwhile (it reads only the survivor lists, both scratches and
     * its copy of this context by then). finish_draws() waits for it: every entry point that
     * touches a surface, the scratch or the counters calls it first. The job and a copy of
     * the draw live here, not on the caller's stack. */
    int defer, pending;
    double returned_at;           /* when the caller's thread returned from the pending draw */
    struct thread_job job;
    struct d3d9emu_draw job_draw;
    struct raster_queue *queue;   /* small draws for the worker (queue.c), made on first use */
};

void finish_draws(struct context *ctx);

/* Add the pipeline counters another thread's context gathered (vertices too: a thread that
 * transformed vertices counted them). */
static inline void add_thread_stats(struct d3d9emu_stats *s, const struct d3d9emu_stats *w)
{
    s->vertices += w->vertices;
    s->triangles += w->triangles;
    s->triangles_clipped += w->triangles_clipped;
    s->triangles_rasterized += w->triangles_rasterized;
    s->fragments += w->fragments;
    s->fast_spans += w->fast_spans;
    s->generic_spans += w->generic_spans;
}

/* queue.c: queue_draw transforms a small solid draw's vertices and queues or rasterizes it
 * (QUEUE_DONE); or leaves them in ctx->vs for the rows to be shared (QUEUE_LARGE, *area its
 * screen box's); QUEUE_NOT: out of memory, nothing done. */
enum { QUEUE_NOT, QUEUE_DONE, QUEUE_LARGE };
int queue_draw(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t first, uint32_t n,
               uint64_t nidx, double *area);
void queue_finish(struct context *ctx);
void queue_free(struct context *ctx);

#define SHARE_UNIT 64
/* The phases of a shared draw: vertices and triangle filtering; rasterization. */
enum { PHASE_FRONT, PHASE_RASTER };
/* Draws (or fills) covering this many pixels are worth the second thread (a full-screen quad). */
#define THREAD_MIN_AREA 65536.0

static inline int owns_row(const struct context *ctx, int y)
{
    return ctx->nthreads == 1 || (y < ctx->split_y) == (ctx->tid == 0);
}

/* Whether this thread owns any row of [r0, r1]. */
static inline int owns_rows(const struct context *ctx, int r0, int r1)
{
    return ctx->nthreads == 1 || (ctx->tid == 0 ? r0 < ctx->split_y : r1 >= ctx->split_y);
}

/* The triangles each thread kept in the first part of a threaded solid draw. */
#define COST_BINS 256
struct survivor {
    uint32_t v[3];                /* local vertex indices, in the assembled order */
    int32_t r0, r1;               /* the rows it may cover (all rows when it needs clipping) */
};
struct shared_lists {
    struct survivor *list[2];
    uint32_t count[2];
    size_t cap;                   /* triangles each list has room for */
    /* each thread's estimate of its survivors' raster cost (pixel units) per bin of rows */
    uint64_t cost[2][COST_BINS];
};

/* Rows per cost bin, as a shift: the raster rectangle's rows in at most COST_BINS bins. */
static inline int cost_bin_shift(const struct derived *d)
{
    int shift = 0;
    while (((d->ry1 - d->ry0 - 1) >> shift) >= COST_BINS) shift++;
    return shift;
}

/* threads.c */
struct pool;
struct pool *pool_new(void);
void pool_free(struct pool *pool);
void pool_post(struct pool *pool, void (*fn)(void *arg), void *arg);
void pool_wait(struct pool *pool);
void spin_backoff(unsigned *spins);   /* one step of a wait loop: pause, later yield */
void pool_barrier(struct pool *pool);
int cpu_count(void);
double now_seconds(void);

/* context.c */
int reserve_scratch(struct scratch *vs, size_t n);
void free_scratch(struct scratch *vs);

/* fetch.c */
void fetch_inputs(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t first, uint32_t k0,
                  uint32_t k1);

/* vertex.c */
void derive_state(struct context *ctx, const struct d3d9emu_vdecl *decl);
void process_vertices(struct context *ctx, const struct d3d9emu_vdecl *decl, uint32_t k0, uint32_t k1);

/* light.c */
void lighting_prepare(struct context *ctx, const struct d3d9emu_vdecl *decl);
void light_point(const struct lighting *L, const float V[3], const float N[3], const float *c0,
                 const float *c1, float out_d[4], float out_s[4]);
void light_vertices(struct context *ctx, const struct d3d9emu_vdecl *decl, const struct fetched *in,
                    uint32_t n, float *vary, int nv);
void phong_vertices(struct context *ctx, const struct d3d9emu_vdecl *decl, const struct fetched *in,
                    uint32_t n, float *vary, int nv);
void phong_pixel(const struct derived *d, const float *p, float out[4]);

/* clip.c */
void draw_primitives(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t first);
uint32_t filter_triangles(struct context *ctx, const struct d3d9emu_draw *draw, uint32_t first,
                          uint32_t k0, uint32_t k1, struct survivor *out, uint64_t cost[COST_BINS]);
void draw_triangle_list(struct context *ctx, const struct survivor *list, uint32_t count,
                        const struct scratch *vs);

/* setup.c */
void setup_and_raster(struct context *ctx, const struct pvert *v[3], const float *var[3],
                      const float *provoking, int64_t expect_sign);

/* fragment.c */
span_fn choose_span(struct context *ctx);
void fragment_single(struct context *ctx, int x, int y, double z, const float *var);

/* lines.c */
void draw_line(struct context *ctx, const struct pvert *a, const struct pvert *b,
               const float *va, const float *vb, const float *provoking);
void draw_point(struct context *ctx, const struct pvert *p, const float *var);

/* helpers */
static inline int64_t floordiv64(int64_t n, int64_t d)   /* d > 0 */
{
    if (n > -(1ll << 52) && n < (1ll << 52)) {
        /* a correctly rounded double quotient is off by at most one: fix it up exactly
         * (much cheaper than a 64-bit integer division) */
        int64_t q = (int64_t)floor((double)n / (double)d);
        int64_t r = n - q * d;
        if (r < 0) q--;
        else if (r >= d) q++;
        return q;
    }
    int64_t q = n / d;
    if ((n % d) < 0) q--;
    return q;
}

/* Screen positions setup accepts: the guard band, with room for rounding. Anything else
 * (which clipping should never produce) is dropped rather than overflow the fixed point. */
static inline int screen_ok(double sx, double sy)
{
    const double lim = 2.0 * D3D9EMU_GUARD_BAND;
    return fabs(sx) <= lim && fabs(sy) <= lim;   /* false for NaN */
}

static inline int64_t snap(double s)
{
    return (int64_t)floor(s * (double)SUBPIX + 0.5);
}

static inline void snap_vertex(struct pvert *p)
{
    p->on_screen = screen_ok(p->sx, p->sy);
    p->X = p->on_screen ? snap(p->sx) : 0;
    p->Y = p->on_screen ? snap(p->sy) : 0;
}

/* Project a clip-space vertex to the screen. The operation order is part of the contract
 * with the reference device (d3d9emu/ref), which repeats it in float64 to snap identically. */
static inline void project_vertex(const struct derived *d, struct pvert *p)
{
    double w = p->clip[3];
    p->sx = d->vx + (1.0 + p->clip[0] / w) * (d->vw * 0.5);
    p->sy = d->vy + (1.0 - p->clip[1] / w) * (d->vh * 0.5);
    p->sz = (float)((double)d->minz + (p->clip[2] / w) * ((double)d->maxz - (double)d->minz));
    p->rhw = (float)(1.0 / w);
    snap_vertex(p);
}

/* Signed distance of a clip-space point to clip plane i (negative = outside). The clip codes
 * of vertex.c and the plane cuts of clip.c both use this, so they always agree. */
static inline double plane_distance(const struct derived *d, int i, const double c[4])
{
    switch (i) {
    case 0: return c[3] - W_EPSILON;         /* w > 0 */
    case 1: return c[2];                     /* near: z >= 0 */
    case 2: return c[3] - c[2];              /* far: z <= w */
    case 3: return c[0] - d->gb_xlo * c[3];
    case 4: return d->gb_xhi * c[3] - c[0];
    case 5: return c[1] - d->gb_ylo * c[3];
    default: return d->gb_yhi * c[3] - c[1];
    }
}

static inline uint32_t clip_code(const struct derived *d, const double c[4])
{
    if (!(isfinite(c[0]) && isfinite(c[1]) && isfinite(c[2]) && isfinite(c[3]))) return CLIP_INVALID;
    uint32_t code = 0;
    for (int i = 0; i < CLIP_PLANES; i++)
        if (plane_distance(d, i, c) < 0.0) code |= 1u << i;
    return code;
}

/* floor(v / SUBPIX) for a fixed-point coordinate: an arithmetic shift (gcc and clang shift
 * negative values arithmetically). */
static inline int64_t floor_px(int64_t v)
{
    return v >> D3D9EMU_SUBPIXEL_BITS;
}

/* a * b + c, rounded once where the machine has FMA. The build keeps gcc from fusing on its
 * own (-ffp-contract=off), so every loop that uses this - generic, scalar twin, SIMD - rounds
 * the same way and their pixels stay bit-identical. */
static inline float madd(float a, float b, float c)
{
#if defined(__FMA__)
    return __builtin_fmaf(a, b, c);
#else
    return a * b + c;
#endif
}

/* NaN-safe saturate: NaN becomes 0, so no NaN reaches the frame. Written as comparisons
 * (not fminf/fmaxf, which become library calls without -ffinite-math-only) so it vectorises. */
static inline float sat(float x)
{
    x = x > 0.0f ? x : 0.0f;
    return x < 1.0f ? x : 1.0f;
}

static inline double sat_d(double x)
{
    x = x > 0.0 ? x : 0.0;
    return x < 1.0 ? x : 1.0;
}

static inline float state_float(const struct d3d9emu_state *s, int rs)
{
    float f;
    memcpy(&f, &s->rs[rs], 4);
    return f;
}


#endif
