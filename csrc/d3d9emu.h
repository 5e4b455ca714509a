/* d3d9emu.h - the C interface the Python layer sees through cffi.
 *
 * Python owns the object model and validates every call; C owns the draw path. The device
 * state lives in a struct d3d9emu_state that Python writes field by field (setters are
 * validate -> store), and a draw is one struct d3d9emu_draw handed to d3d9emu_draw().
 * Like d3d9types.h this file is also a cffi cdef: plain #defines and declarations only.
 */
#ifndef D3D9EMU_H
#define D3D9EMU_H
#include "d3d9types.h"

/* Emulator limits (reported honestly through D3DCAPS9). */
#define D3D9EMU_MAX_STREAMS 16
#define D3D9EMU_MAX_LIGHTS 8
#define D3D9EMU_MAX_TARGET_SIZE 8192
#define D3D9EMU_GUARD_BAND 16384
#define D3D9EMU_SUBPIXEL_BITS 8
#define D3D9EMU_MAX_PRIMITIVES 16777215
#define D3D9EMU_MAX_VERTEX_INDEX 16777215
#define D3D9EMU_MAX_STREAM_STRIDE 508
#define D3D9EMU_MAX_POINT_SIZE 256
#define D3D9EMU_MAX_VARYINGS 32
#define D3D9EMU_MAX_TEXCOORDS 8
#define D3D9EMU_RENDER_STATE_SLOTS 256 /* d3d9emu_state.rs[]: D3DRENDERSTATETYPE values are below */

/* d3d9emu_render_state_info bits: what csrc/render_states.h says of a render state. A known
 * state with neither USED nor NO_EFFECT is stored and read back but not emulated. */
#define D3D9EMU_RS_KNOWN 0x1           /* a D3DRENDERSTATETYPE value */
#define D3D9EMU_RS_FLOAT 0x2           /* holds the bits of a float */
#define D3D9EMU_RS_USED 0x4            /* the pipeline honours it */
#define D3D9EMU_RS_NO_EFFECT 0x8       /* it cannot change a frame with d3d9emu's caps */

/* state.options bits */
#define D3D9EMU_OPT_FORCE_GENERIC 0x1
#define D3D9EMU_OPT_NO_SIMD 0x2        /* the fast paths' portable C loops instead of intrinsics */

/* Where a draw writes. Python keeps the numpy arrays behind these pointers alive. */
struct d3d9emu_target {
    uint8_t *color;
    int32_t color_pitch;
    uint32_t color_format;
    uint32_t width;
    uint32_t height;
    uint8_t *depth;
    int32_t depth_pitch;
    uint32_t depth_format;   /* D3DFMT_UNKNOWN when no depth-stencil surface is bound */
    uint32_t depth_width;
    uint32_t depth_height;
};

/* The device state a draw reads. rs[] is indexed by D3DRS_*; lights[] holds the first
 * num_lights enabled lights in index order (D3D9 uses at most 8, docs/behaviour.md §3.7). */
struct d3d9emu_state {
    uint32_t rs[256];
    D3DMATRIX world;
    D3DMATRIX view;
    D3DMATRIX projection;
    D3DVIEWPORT9 viewport;
    RECT scissor;
    D3DMATERIAL9 material;
    uint32_t num_lights;
    D3DLIGHT9 lights[8];
    struct d3d9emu_target target;
    uint32_t options;
    uint32_t threads;          /* 1: one thread; 2: two; 0: two where the machine has them */
};

/* A vertex declaration, classified once at creation: for each input the fixed-function
 * pipeline reads, the index of the element that feeds it, or -1. */
struct d3d9emu_vdecl {
    uint32_t num_elements;
    D3DVERTEXELEMENT9 elements[64];
    int32_t position;          /* POSITION0 or POSITIONT0 */
    uint32_t pretransformed;   /* 1 when position is POSITIONT (XYZRHW) */
    int32_t normal;
    int32_t psize;
    int32_t color[2];
    int32_t texcoord[8];
};

struct d3d9emu_stream {
    const uint8_t *data;       /* already advanced by the stream offset */
    uint32_t stride;
    uint32_t size;             /* bytes readable from data */
};

/* One draw. Vertex j of a non-indexed draw is vertex number first_vertex + j; index k of an
 * indexed draw names vertex number base_vertex + indices[k]. Every vertex number the draw
 * fetches must lie in [0, vertex_limit): Python derives the limit from the stream sizes, and
 * C checks every index against it before it reads a vertex. */
struct d3d9emu_draw {
    uint32_t primitive_type;
    uint32_t primitive_count;
    uint32_t first_vertex;
    int32_t base_vertex;
    uint32_t vertex_limit;
    uint32_t index_size;       /* 0: not indexed; 2 or 4 bytes */
    const void *indices;       /* already advanced to the first index of the draw */
    const struct d3d9emu_vdecl *decl;
    struct d3d9emu_stream streams[16];
};

/* Why the last call failed, for the Python error message. */
struct d3d9emu_error {
    int64_t index_position;    /* position in the index list of the bad index, or -1 */
    int64_t vertex;            /* the vertex number it named */
};

/* Counters since the context was created (benchmarks read them). */
struct d3d9emu_stats {
    uint64_t draws;
    uint64_t vertices;
    uint64_t triangles;        /* assembled */
    uint64_t triangles_clipped;
    uint64_t triangles_rasterized;
    uint64_t fragments;        /* pixels that reached the depth test */
    uint64_t fast_spans;
    uint64_t generic_spans;
    uint64_t threaded_draws;   /* draws shared with the worker thread */
    uint64_t private_vertex_draws; /* of those, draws whose threads transformed their own vertices */
    uint64_t busy_ns_main;     /* time each thread worked on shared draws */
    uint64_t busy_ns_worker;
    uint64_t threaded_fills;   /* Clear fills shared with the worker thread */
    uint64_t threaded_readbacks; /* to_rgba read-backs shared with the worker thread */
    uint64_t deferred_draws;   /* shared draws that returned before the worker had finished */
    uint64_t queued_draws;     /* small draws rasterized whole by the worker (queue.c) */
    uint64_t draws_beside_queue; /* small draws rasterized by the caller while the worker drew */
};

/* Output of d3d9emu_process_vertices: one record per vertex. */
struct d3d9emu_processed_vertex {
    float x; float y; float z; float rhw;
    float diffuse[4];
    float specular[4];
};

struct d3d9emu_context;

struct d3d9emu_context *d3d9emu_context_new(void);
void d3d9emu_context_free(struct d3d9emu_context *ctx);
struct d3d9emu_state *d3d9emu_context_state(struct d3d9emu_context *ctx);
struct d3d9emu_stats *d3d9emu_context_stats(struct d3d9emu_context *ctx);
struct d3d9emu_error *d3d9emu_context_error(struct d3d9emu_context *ctx);
void d3d9emu_state_reset(struct d3d9emu_state *s, uint32_t zenable, uint32_t width, uint32_t height);
int d3d9emu_render_state_known(uint32_t rs);
uint32_t d3d9emu_render_state_info(uint32_t rs);      /* D3D9EMU_RS_* bits; 0 for an unknown state */
const char *d3d9emu_render_state_name(uint32_t rs);   /* "D3DRS_ZENABLE", or NULL */
/* Vertices count primitives of a type use (docs/behaviour.md §7.1); 0 for an unknown type. */
uint64_t d3d9emu_primitive_vertices(uint32_t type, uint64_t count);
uint32_t d3d9emu_decltype_size(uint32_t type);
void d3d9emu_fill(struct d3d9emu_context *ctx, uint8_t *base, int32_t pitch, uint32_t bpp, int32_t x0,
                  int32_t y0, int32_t x1, int32_t y1, uint32_t value, uint32_t keep);
/* Clear's depth and stencil fill, encoded for the surface's depth format. */
HRESULT d3d9emu_clear_depth(struct d3d9emu_context *ctx, uint8_t *base, int32_t pitch, uint32_t format,
                            int32_t x0, int32_t y0, int32_t x1, int32_t y1, uint32_t flags, double z,
                            uint32_t stencil);
void d3d9emu_read_rgba(struct d3d9emu_context *ctx, const uint8_t *src, int32_t pitch, int32_t width,
                       int32_t height, uint32_t format, uint8_t *dst);
HRESULT d3d9emu_draw(struct d3d9emu_context *ctx, const struct d3d9emu_draw *draw);
/* Wait for the worker thread's part of the last draw (see schedule.c): before reading or
 * releasing a surface, or reading the counters. */
void d3d9emu_finish(struct d3d9emu_context *ctx);
HRESULT d3d9emu_process_vertices(struct d3d9emu_context *ctx, const struct d3d9emu_draw *draw,
                                 uint32_t count, struct d3d9emu_processed_vertex *out);

/* ID3DXEffect's float constant uploads (effect_upload.c, built by d3d9emu/d3dx/effect.py). */
struct d3d9emu_fx_copy {
    float *dst;            /* the first of `regs` registers of 4 floats */
    const float *src;      /* the parameter's value */
    uint32_t regs;
    uint32_t inner;        /* components taken per register (the rest are written 0) */
    uint32_t reg_step;     /* floats of src between registers */
    uint32_t comp_step;    /* floats of src between components */
    uint64_t bit;          /* the parameter's dirty bit */
};
void d3d9emu_fx_upload(const struct d3d9emu_fx_copy *ops, uint32_t n, uint64_t dirty);

#endif
