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
#define D3D9EMU_MAX_VARYINGS 40    /* ps_3_0 reads v0..v9, ps_2_0 v0, v1, t0..t7: 40 components */
#define D3D9EMU_MAX_TEXCOORDS 8
/* One resource (a vertex or index buffer, a mesh's buffers) is at most this many bytes: a larger
 * request is D3DERR_OUTOFVIDEOMEMORY (D3DPOOL_DEFAULT) or E_OUTOFMEMORY (the other pools), as a
 * driver out of memory answers. It is also GetAvailableTextureMem's answer. */
#define D3D9EMU_MAX_RESOURCE_BYTES 536870912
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

/* Shaders on the C device (docs/shader-vm.md, "The integrated pipeline"). Python lowers each
 * shader once (d3d9emu/vm/lower.py) and describes it to C in a struct d3d9emu_shader; per draw it
 * points the state at the bound ones, their constant files and the draw's linkage (struct
 * d3d9emu_link, d3d9emu/vm/stage.py), which derive.c copies into the draw's snapshot. */
struct d3d9emu_vm;

/* A lowered shader: its VM program and what a draw copies from the constants for it. */
struct d3d9emu_shader {
    const struct d3d9emu_vm *vm;
    uint32_t relative;         /* the program indexes the float constants at run time */
    int32_t max_int;           /* highest i# / b# register it reads or defines; -1: none */
    int32_t max_bool;
    uint32_t ndef_f;           /* def c#: register def_f_reg[k], bits def_f[4k .. 4k + 3] */
    const uint32_t *def_f_reg;
    const uint32_t *def_f;
    uint32_t ndef_i;           /* defi i#: def_i_reg[k], values def_i[4k ..] */
    const uint32_t *def_i_reg;
    const int32_t *def_i;
    uint32_t ndef_b;           /* defb b#: def_b_reg[k], value def_b[k] */
    const uint32_t *def_b_reg;
    const uint32_t *def_b;
    uint32_t npro;             /* the registers the prologue leaves for the body */
    const uint32_t *pro_reg;
};

/* One shader stage of the device state: the bound shader (NULL: fixed function) and the
 * device's constant files (float registers nf: the current vertex-processing mode's). */
struct d3d9emu_stage {
    const struct d3d9emu_shader *shader;
    const float *f;
    uint32_t nf;
    const int32_t *i;
    uint32_t ni;
    const int32_t *b;
    uint32_t nb;
};

/* struct d3d9emu_vsrc.kind: where a per-vertex value comes from */
#define D3D9EMU_SRC_CONST 0        /* value */
#define D3D9EMU_SRC_VS 1           /* vertex shader VM register index (sat: clamped to [0, 1]) */
#define D3D9EMU_SRC_FF 2           /* fixed-function colour component index: diffuse rgba 0-3, specular 4-7 */
#define D3D9EMU_SRC_FETCH 3        /* fetched element array index / 4, component index % 4 */
#define D3D9EMU_SRC_POINT_SIZE 4   /* D3DRS_POINTSIZE */
/* struct d3d9emu_psrc.kind: where a pixel shader input comes from */
#define D3D9EMU_PIN_CONST 0        /* value */
#define D3D9EMU_PIN_VARYING 1      /* varying index (sat: clamped to [0, 1], ps_1_x / ps_2_x colours) */
#define D3D9EMU_PIN_POS_X 2        /* vPos */
#define D3D9EMU_PIN_POS_Y 3
#define D3D9EMU_PIN_FACE 4         /* vFace: +1 clockwise on screen, -1 counter-clockwise */

/* A per-vertex value: a source, plus (add >= 0) the vertex shader register add with the same
 * clamp (the fixed-function pixel stage's diffuse + specular). */
struct d3d9emu_vsrc {
    uint8_t kind;
    uint8_t sat;
    uint16_t pad;
    int32_t index;
    int32_t add;
    float value;
};

struct d3d9emu_psrc {
    uint8_t kind;
    uint8_t sat;
    uint16_t pad;
    uint32_t reg;              /* the pixel shader's VM register */
    int32_t index;
    float value;
};

/* How the vertex stage feeds the pixel stage in a draw with shaders (ref/linkage.py defines
 * it): the declaration's elements fetched, the vertex shader's inputs, the clip position and
 * point size, the varyings (only what the pixel stage reads) and the pixel shader's inputs and
 * outputs. Fixed-function vertex processing gives its colours (D3D9EMU_SRC_FF) and fetched
 * elements; a fixed-function pixel stage reads varyings 0-3 as its colour. */
struct d3d9emu_link {
    uint32_t nfetch;           /* element arrays fetched: fetch[j] the element, -1: (0, 0, 0, 0) */
    int32_t fetch[16];
    uint32_t nvin;             /* vertex shader inputs: register vin_reg[k] <- array vin_src[k] / 4, comp % 4 */
    uint32_t vin_reg[64];
    uint8_t vin_src[64];
    int32_t vin_psize;         /* the register that gets D3DRS_POINTSIZE (oPts' stage default), or -1 */
    struct d3d9emu_vsrc pos[4];   /* clip position (vertex shader draws) */
    struct d3d9emu_vsrc psize;
    uint32_t nv;
    struct d3d9emu_vsrc vary[40];
    uint64_t flat_mask;        /* the COLOR varyings, which D3DSHADE_FLAT takes from the provoking vertex */
    uint32_t npin;
    struct d3d9emu_psrc pin[48];
    int32_t color[4];          /* the pixel shader's oC0 registers (-1: 0) and oDepth (-1: none) */
    int32_t depth;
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
    struct d3d9emu_stage vs;   /* shaders: the bound ones and their constants */
    struct d3d9emu_stage ps;
    const struct d3d9emu_link *link;   /* the draw's linkage; NULL: no shader runs */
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
    uint64_t shaded_vertices;  /* vertices a vertex shader ran on */
    uint64_t shaded_fragments; /* fragments a pixel shader ran on (those that passed early depth) */
    uint64_t shader_blocks;    /* blocks of 16 lanes the pixel shader ran */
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
/* clip: NULL, or 4 doubles a vertex for the clip-space positions (d3d9emu.compare) */
HRESULT d3d9emu_process_vertices(struct d3d9emu_context *ctx, const struct d3d9emu_draw *draw,
                                 uint32_t count, struct d3d9emu_processed_vertex *out, double *clip);

#endif
