/* internal.h - what the pipeline stages share; not seen by Python, and not the threads.
 *
 * A draw runs: fetch (fetch.c) -> transform & light (vertex.c, light.c) -> assemble, clip,
 * cull (clip.c) -> setup and row traversal (setup.c) -> fragment spans (fragment.c, with its
 * AVX-512 twin fragment_avx512.c), with lines and points in lines.c. A stage reads the draw
 * through two pointers: the draw's snapshot of the device state (struct draw_state, read-only)
 * and the raster state of the thread that runs it (struct raster: the rows it owns, its span
 * functions, its counters). The vertices it reads or writes are passed as an explicit
 * struct scratch. There is no global state, and a stage knows nothing of how draws are shared
 * between threads beyond owns_row() (the scheduler, schedule.h, is not included here).
 */
#ifndef D3D9EMU_INTERNAL_H
#define D3D9EMU_INTERNAL_H
#include <math.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include "d3d9emu.h"
#include "shader_vm_internal.h"

/* The AVX-512 loops (fragment_avx512.c, light.c, vertex.c) and their portable C twins: chosen
 * at build time by the compiler's target (-march=native), at run time by D3D9EMU_OPT_NO_SIMD. */
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512DQ__) && defined(__FMA__)
#include <immintrin.h>
#define HAVE_AVX512 1
#else
#define HAVE_AVX512 0
#endif

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

#define SUBPIX (1 << D3D9EMU_SUBPIXEL_BITS)   /* fixed-point units per pixel */
#define HALF_SUBPIX (SUBPIX / 2)
#define BATCH 64                               /* fragments per batch of the generic span */
#define MAXV D3D9EMU_MAX_VARYINGS

/* The public structures' array sizes are literals (cffi reads them); tie them to their names. */
#define STATE_FIELD(f) (((struct d3d9emu_state *)0)->f)
_Static_assert(ARRAY_LEN(STATE_FIELD(rs)) == D3D9EMU_RENDER_STATE_SLOTS, "rs[] is indexed by D3DRS_*");
_Static_assert(ARRAY_LEN(STATE_FIELD(lights)) == D3D9EMU_MAX_LIGHTS, "one slot per active light");
_Static_assert(ARRAY_LEN(((struct d3d9emu_draw *)0)->streams) == D3D9EMU_MAX_STREAMS, "one per stream");
_Static_assert(ARRAY_LEN(((struct d3d9emu_vdecl *)0)->elements) == MAXD3DDECLLENGTH, "D3D9's limit");
_Static_assert(ARRAY_LEN(((struct d3d9emu_vdecl *)0)->texcoord) == D3D9EMU_MAX_TEXCOORDS, "one per set");
_Static_assert(ARRAY_LEN(((struct d3d9emu_processed_vertex *)0)->diffuse) == 4, "rgba");
#define LINK_FIELD(f) (((struct d3d9emu_link *)0)->f)
_Static_assert(ARRAY_LEN(LINK_FIELD(vary)) == D3D9EMU_MAX_VARYINGS, "a source per varying");
_Static_assert(ARRAY_LEN(LINK_FIELD(vin_reg)) == ARRAY_LEN(LINK_FIELD(vin_src)), "vertex shader inputs");
_Static_assert(D3D9EMU_MAX_VARYINGS <= 64, "flat_mask has a bit per varying");
_Static_assert(D3D9EMU_VM_LANES == 16, "the shader stages gather blocks of 16");
#define MAX_FETCH ARRAY_LEN(LINK_FIELD(fetch))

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

/* Vertex scratch, grown on demand (context.c): fetched inputs, transformed vertices, their
 * varyings (nv floats per vertex). Which scratch a stage works on is always an argument. */
struct scratch {
    struct pvert *pv;
    float *vary;
    struct fetched in;
    void *in_block;
    size_t cap;
    /* draws with shaders: the elements the link fetches (nfetch float4 arrays of cap vertices)
     * and, after them, the fixed-function colours (8 floats a vertex), ext_arrays in all */
    float *ext;
    size_t ext_arrays;
};

/* Fetched element array j of a draw with shaders, and the fixed-function colours after the
 * nfetch arrays. */
static inline float (*ext_array(const struct scratch *vs, uint32_t j))[4]
{
    return (float (*)[4])(vs->ext + (size_t)j * vs->cap * 4);
}

/* Depth formats by storage class. */
enum depth_class { DEPTH_NONE, DEPTH_16, DEPTH_24, DEPTH_32, DEPTH_32F };

/* A depth-stencil format's class and the scale of its unorm value, 2^bits - 1 (1 for D32F). */
static inline enum depth_class depth_format_class(uint32_t format, double *scale)
{
    switch (format) {
    case D3DFMT_D16: case D3DFMT_D16_LOCKABLE: *scale = 65535.0; return DEPTH_16;
    case D3DFMT_D24S8: case D3DFMT_D24X8: *scale = 16777215.0; return DEPTH_24;
    case D3DFMT_D32: *scale = 4294967295.0; return DEPTH_32;
    case D3DFMT_D32F_LOCKABLE: *scale = 1.0; return DEPTH_32F;
    default: *scale = 0.0; return DEPTH_NONE;
    }
}

/* What the fragment stage does, derived from the render states at each draw. */
/* The stencil function and operations of one face (stencil.c). */
struct stencil_face {
    int func, fail, zfail, pass;
};

struct frag_state {
    int ztest, zwrite, zfunc;
    /* stencil (stencil.c): STENCILENABLE with a D24S8 surface; sface[1] for counter-clockwise
     * triangles when two_sided */
    int stencil, two_sided;
    uint32_t sref, smask, swmask;
    struct stencil_face sface[2];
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
    int specular;               /* SPECULARENABLE (the vertex stage adds the specular colour) */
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
 * colours the material sources read (at draw_state.phong_c0 / phong_c1, or -1). */
#define PHONG_V 0
#define PHONG_N 3
#define PHONG_NLEN 6
#define PHONG_COLORS 7
_Static_assert(PHONG_COLORS + 8 <= MAXV, "Phong's varyings fit a vertex");
_Static_assert(8 <= MAXV, "ProcessVertices keeps diffuse and specular apart: 8 varyings");

/* Fragments gathered for the pixel shader (pixel_shader.c): lane l is pixel (x[l], y[l]),
 * its inputs in the lanes of the VM's input registers, its quantised depth in zq / zf when
 * the depth test ran before the shader. Lanes n.. have y -1. */
struct ps_block {
    int n;
    int32_t x[16], y[16];
    uint32_t zq[16];
    float zf[16];
    /* the triangle adding fragments (struct tri seq) and the box of the fragments earlier
     * primitives left waiting (x0 > x1: none), which alone can share a pixel with its own */
    uint64_t seq;
    int32_t x0, y0, x1, y1;
    uint8_t ccw[16];             /* the lane's triangle is counter-clockwise (two-sided stencil) */
};

struct raster;
struct tri;
/* A span function draws the pixels [xl, xr] of row y of a set-up triangle. */
typedef void (*span_fn)(struct raster *r, const struct tri *t, int y, int xl, int xr);
/* Rasterize a whole triangle whose unclipped bounding box is within 16 x 16 pixels; X, Y are
 * its snapped vertices in clockwise order. */
typedef void (*small_fn)(struct raster *r, const struct tri *t, const int64_t X[3], const int64_t Y[3],
                         int row0, int row1);

/* A shader stage of one draw: its program, the constants the program reads (the snapshot's
 * copies, def/defi/defb values in place) and what the prologue left for the body, one value a
 * register (every lane holds it). */
struct stage_draw {
    const struct d3d9emu_vm *vm;
    vm_exec_fn exec;             /* the native or (D3D9EMU_OPT_NO_SIMD) the portable VM */
    struct d3d9emu_vm_uniforms u;
    uint32_t npro;
    const uint32_t *pro_reg;     /* the shader's list (it outlives every draw that uses it) */
    const float *pro_val;        /* the snapshot's values */
};

/* One draw's snapshot of the device state: everything a stage reads, derived from struct
 * d3d9emu_state when the draw starts (derive_state). It never changes while a draw or a job
 * reads it: a queued or deferred job holds it (holds > 0), and the next draw derives into a
 * copy instead. */
struct draw_state {
    double wvp[4][4];
    float wv[4][4];
    float normal_matrix[3][3];
    double vx, vy, vw, vh;       /* viewport */
    float minz, maxz;
    int pt_zclip;                /* pre-transformed z is clipped to [0, 1] (derive_viewport) */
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
    struct d3d9emu_target target;   /* where the draw writes */
    uint32_t options;            /* D3D9EMU_OPT_* */
    span_fn span;                /* the span function for these states (choose_span) */
    small_fn small;              /* and the small-triangle path, or NULL */
    /* shaders (derive_shaders): link_on when the varyings come from d3d9emu_link (a shader
     * runs), vs_on / ps_on when the vertex / pixel shader does; the pixel stage is fixed
     * function on varyings 0-3 without ps_on */
    int link_on, vs_on, ps_on;
    struct stage_draw vs, ps;
    struct d3d9emu_link link;
    uint64_t flat_mask;          /* the varyings D3DSHADE_FLAT takes from the provoking vertex */
    int slot;                    /* which of the device's snapshots this is (derive.h) */
    atomic_int holds;            /* jobs that may still read it after their call returned */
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
    int col0;
    int persp;                   /* 0 when 1/w is the same at the three vertices */
    int ccw;                     /* counter-clockwise on screen (two-sided stencil) */
    /* depth: in [0, 1] units (double), and for unorm formats a 64-bit fixed-point walk
     * Z(x, y) = Z + dZx (x - col0) when zint (always, but for degenerate slivers) */
    double rz, dzdx, dzdy;
    int zint;
    int64_t Z, dZx, dZy, zmax;
    double riw, diwdy;
    float diwdx;
    double rv[MAXV], dady[MAXV];  /* varyings (times 1/w when persp) at (col0, y) */
    float dadx[MAXV];
    float flat[MAXV];            /* provoking-vertex varyings for D3DSHADE_FLAT */
    float face;                  /* vFace: +1 clockwise on screen, -1 counter-clockwise */
    uint64_t seq;                /* this thread's count of set-up triangles (pixel_shader.c) */
};


/* The raster state of one thread: what it draws with during one draw or job. The context keeps
 * one per thread (the calling thread's and the worker's), so it lives as long as the thread;
 * raster_begin binds it to a draw. A shared draw gives thread tid of nthreads the rows it owns
 * (owns_row); any split gives the same pixels, since each pixel has one writer, in primitive
 * order. */
struct raster {
    const struct draw_state *d;   /* the draw's snapshot */
    int tid, nthreads;            /* this thread's part of the draw */
    int split_y;                  /* with two: thread 0 owns the rows above split_y, 1 the rest */
    span_fn span;                 /* the span function and small-triangle path for d */
    small_fn small;               /* NULL when no small-triangle path applies */
    struct d3d9emu_stats stats;   /* this thread's pipeline counters, added to the context's */
    /* shaders: this thread's VM register files (D3D9EMU_VM_MAX_REGS registers each, allocated
     * on the context's first shader draw) and the pixel shader's block being gathered */
    float *vsregs, *psregs;
    struct ps_block blk;
    uint64_t tri_seq;             /* triangles set up (struct tri seq) */
};

/* Bind a thread's raster state to a draw, as part tid of nthreads (the rows all its own when
 * nthreads is 1). */
static inline void raster_begin(struct raster *r, const struct draw_state *d, int tid, int nthreads);

/* Row ownership: all the stages know about threads. */
static inline int owns_row(const struct raster *r, int y)
{
    return r->nthreads == 1 || (y < r->split_y) == (r->tid == 0);
}

/* Whether this thread owns any row of [r0, r1]. */
static inline int owns_rows(const struct raster *r, int r0, int r1)
{
    return r->nthreads == 1 || (r->tid == 0 ? r0 < r->split_y : r1 >= r->split_y);
}

/* Whether another thread walks the same primitives (owning other rows). */
static inline int rows_shared(const struct raster *r)
{
    return r->nthreads > 1;
}

/* A primitive every thread walks is counted by one of them. */
static inline int counts_primitives(const struct raster *r)
{
    return r->tid == 0;
}

/* A triangle that survived culling in the first part of a shared solid draw (clip.c's
 * filter_triangles), and the cost histogram the split row is chosen from. */
#define COST_BINS 256
struct survivor {
    uint32_t v[3];                /* local vertex indices, in the assembled order */
    int32_t r0, r1;               /* the rows it may cover (all rows when it needs clipping) */
};

/* Rows per cost bin, as a shift: the raster rectangle's rows in at most COST_BINS bins. */
static inline int cost_bin_shift(const struct draw_state *d)
{
    int shift = 0;
    while (((d->ry1 - d->ry0 - 1) >> shift) >= COST_BINS) shift++;
    return shift;
}

/* The vertices n primitives of a type use, a n + b (docs/behaviour.md §7.1); 0 for an unknown
 * type. The one place the rule lives: Python reads it through d3d9emu_primitive_vertices. */
struct primitive_rule { uint8_t a, b; };
static inline struct primitive_rule primitive_rule(uint32_t type)
{
    static const struct primitive_rule rules[] = {
        [D3DPT_POINTLIST] = {1, 0}, [D3DPT_LINELIST] = {2, 0}, [D3DPT_LINESTRIP] = {1, 1},
        [D3DPT_TRIANGLELIST] = {3, 0}, [D3DPT_TRIANGLESTRIP] = {1, 2}, [D3DPT_TRIANGLEFAN] = {1, 2},
    };
    const struct primitive_rule none = {0, 0};
    return type < ARRAY_LEN(rules) ? rules[type] : none;
}

static inline uint64_t primitive_vertices(uint32_t type, uint64_t count)
{
    const struct primitive_rule r = primitive_rule(type);
    return r.a ? r.a * count + r.b : 0;
}

/* The smallest and largest of indices [i0, i1) of an indexed draw, in branch-free loops that
 * vectorise. */
static inline void index_range(const struct d3d9emu_draw *draw, uint64_t i0, uint64_t i1, uint32_t *imin,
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

/* context.c */
int reserve_scratch(struct scratch *vs, size_t n, const struct draw_state *d);
void free_scratch(struct scratch *vs);

/* fetch.c */
void fetch_inputs(const struct draw_state *d, struct scratch *vs, const struct d3d9emu_draw *draw, uint32_t first,
                  uint32_t k0, uint32_t k1);

/* vertex.c */
void process_vertices(struct raster *r, struct scratch *vs, const struct d3d9emu_vdecl *decl, uint32_t k0,
                      uint32_t k1);

/* light.c */
void lighting_prepare(struct lighting *L, const struct d3d9emu_state *s, const struct d3d9emu_vdecl *decl);
void light_vertices(const struct raster *r, const struct d3d9emu_vdecl *decl, const struct fetched *in,
                    uint32_t n, float *vary, int nv);
void phong_vertices(const struct raster *r, const struct fetched *in, uint32_t n, float *vary, int nv);
void phong_pixel(const struct draw_state *d, const float *p, float out[4]);

/* clip.c */
void draw_primitives(struct raster *r, const struct scratch *vs, const struct d3d9emu_draw *draw, uint32_t first);
uint32_t filter_triangles(struct raster *r, const struct scratch *vs, const struct d3d9emu_draw *draw,
                          uint32_t first, uint32_t k0, uint32_t k1, struct survivor *out,
                          uint64_t cost[COST_BINS]);
void draw_triangle_list(struct raster *r, const struct scratch *vs, const struct survivor *list,
                        uint32_t count);

/* setup.c */
void setup_and_raster(struct raster *r, const struct pvert *v[3], const float *var[3], const float *provoking,
                      int64_t expect_sign);

/* fragment.c */
span_fn choose_span(const struct draw_state *d, small_fn *small);
void fragment_single(struct raster *r, int x, int y, double z, const float *var);
/* stencil.c: the stencil test and operations on n D24S8 pixels dp for the fragments m[i] != 0
 * (alpha test passed), with zpass[i] the depth test's result; m[i] becomes whether the fragment
 * passed both and goes on to be written. */
void stencil_batch(const struct frag_state *fs, int ccw, uint32_t *dp, int n, uint8_t *m, const uint8_t *zpass);

/* vertex_shader.c */
void shader_vertices(struct raster *r, struct scratch *vs, uint32_t k0, uint32_t k1);
void link_ff_vertices(const struct raster *r, struct scratch *vs, uint32_t k0, uint32_t k1);

/* pixel_shader.c */
void span_shader(struct raster *r, const struct tri *t, int y, int xl, int xr);
void shader_fragment(struct raster *r, int x, int y, double z, const float *var);
void shader_flush(struct raster *r);
void shader_bind(struct raster *r);

/* lines.c */
void draw_line(struct raster *r, const struct pvert *a, const struct pvert *b, const float *va, const float *vb,
               const float *provoking);
void draw_point(struct raster *r, const struct pvert *p, const float *var);

static inline void raster_begin(struct raster *r, const struct draw_state *d, int tid, int nthreads)
{
    r->d = d;
    r->tid = tid;
    r->nthreads = nthreads;
    r->split_y = d->ry1;
    r->span = d->span;
    r->small = d->small;
    if (d->vs_on || d->ps_on) shader_bind(r);
}

/* The end of a walk over a draw's primitives: the pixel shader's last block. */
static inline void raster_end(struct raster *r)
{
    if (r->d->ps_on) shader_flush(r);
}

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
static inline void project_vertex(const struct draw_state *d, struct pvert *p)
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
static inline double plane_distance(const struct draw_state *d, int i, const double c[4])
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

static inline uint32_t clip_code(const struct draw_state *d, const double c[4])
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

/* Whether a triangle of doubled signed area `area` (snapped, y down: > 0 clockwise) is culled
 * by D3DRS_CULLMODE; degenerate ones always are (docs/behaviour.md §2.1). */
static inline int culled(int cull, int64_t area)
{
    if (area == 0) return 1;
    if (cull == D3DCULL_CW) return area > 0;
    if (cull == D3DCULL_CCW) return area < 0;
    return 0;
}

/* Unorm depth d = round(z (2^n - 1)) of the clamped z (docs/behaviour.md §5.3): the fragment
 * stage's and Clear's. */
static inline uint32_t quantize_depth(double z, double scale)
{
    return (uint32_t)(sat_d(z) * scale + 0.5);
}

static inline float state_float(const struct d3d9emu_state *s, int rs)
{
    float f;
    memcpy(&f, &s->rs[rs], 4);
    return f;
}


#endif
