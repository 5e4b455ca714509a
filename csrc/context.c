/* context.c - creation of a rasterizer context and its scratch memory. */
#include <stdlib.h>
#include <string.h>
#include "context.h"

struct d3d9emu_context *d3d9emu_context_new(void)
{
    struct context *ctx = calloc(1, sizeof(*ctx));
    if (ctx) {
        schedule_init(&ctx->sched);
        ctx->raster[0].nthreads = ctx->raster[1].nthreads = 1;
        for (int t = 0; t < 2; t++) memset(ctx->raster[t].blk.y, 0xff, sizeof(ctx->raster[t].blk.y));
    }
    return (struct d3d9emu_context *)ctx;
}

void d3d9emu_context_free(struct d3d9emu_context *c)
{
    struct context *ctx = (struct context *)c;
    if (!ctx) return;
    finish_draws(ctx);
    schedule_free(ctx);
    device_free(&ctx->dev);
    for (int t = 0; t < 2; t++) {
        free(ctx->raster[t].vsregs);
        free(ctx->raster[t].psregs);
    }
    free_scratch(&ctx->vs);
    free(ctx);
}

/* The threads' VM register files, made on the first draw with a shader: the largest register
 * file a program may have (untouched pages cost nothing), so no draw ever grows one another
 * thread may be using. Returns 0 without memory. */
int reserve_vm_registers(struct context *ctx)
{
    const size_t bytes = (size_t)D3D9EMU_VM_MAX_REGS * D3D9EMU_VM_LANES * sizeof(float);
    for (int t = 0; t < 2; t++) {
        struct raster *r = &ctx->raster[t];
        if (!r->vsregs) r->vsregs = aligned_alloc(64, bytes);
        if (!r->psregs) r->psregs = aligned_alloc(64, bytes);
        if (!r->vsregs || !r->psregs) return 0;
    }
    return 1;
}

struct d3d9emu_state *d3d9emu_context_state(struct d3d9emu_context *c)
{
    return &((struct context *)c)->dev.state;
}

struct d3d9emu_stats *d3d9emu_context_stats(struct d3d9emu_context *c)
{
    return &((struct context *)c)->stats;
}

struct d3d9emu_error *d3d9emu_context_error(struct d3d9emu_context *c)
{
    return &((struct context *)c)->error;
}

/* Element arrays a draw with shaders fetches (plus 2 for the fixed-function colours). */
static size_t ext_arrays(const struct draw_state *d)
{
    return d && d->link_on ? d->link.nfetch + 2 : 0;
}

/* Room for n transformed vertices (+ their varyings) and n fetched inputs, and what the draw
 * d (or NULL) fetches for its shaders. Returns 0 on allocation failure, leaving the old
 * buffers intact. */
int reserve_scratch(struct scratch *vs, size_t n, const struct draw_state *d)
{
    const size_t arrays = ext_arrays(d);
    if (n <= vs->cap && arrays <= vs->ext_arrays) return 1;
    size_t cap = vs->cap ? vs->cap : 1024;
    while (cap < n) cap *= 2;
    if (cap != vs->cap) {
        struct pvert *pv = malloc(cap * sizeof(*pv));
        float *vary = malloc(cap * MAXV * sizeof(float));
        /* fetched inputs: pos, normal, color0, color1 (float4 each) + psize */
        void *block = malloc(cap * (4 * 4 * sizeof(float) + sizeof(float)));
        if (!pv || !vary || !block) {
            free(pv);
            free(vary);
            free(block);
            return 0;
        }
        const size_t keep = vs->ext_arrays;
        free_scratch(vs);
        vs->pv = pv;
        vs->vary = vary;
        vs->in_block = block;
        float (*f4)[4] = block;
        vs->in.pos = f4;
        vs->in.normal = f4 + cap;
        vs->in.color0 = f4 + 2 * cap;
        vs->in.color1 = f4 + 3 * cap;
        vs->in.psize = (float *)(f4 + 4 * cap);
        vs->cap = cap;
        vs->ext_arrays = keep;      /* reallocated below at the new size */
    }
    const size_t want = arrays > vs->ext_arrays ? arrays : vs->ext_arrays;
    if (want) {
        float *ext = malloc(want * cap * 4 * sizeof(float));
        if (!ext) {
            vs->ext_arrays = 0;
            free(vs->ext);
            vs->ext = NULL;
            return 0;
        }
        free(vs->ext);
        vs->ext = ext;
    }
    vs->ext_arrays = want;
    return 1;
}

void free_scratch(struct scratch *vs)
{
    free(vs->pv);
    free(vs->vary);
    free(vs->in_block);
    free(vs->ext);
    memset(vs, 0, sizeof(*vs));
}
