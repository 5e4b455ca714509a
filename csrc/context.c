/* context.c - creation of a rasterizer context and its scratch memory. */
#include <stdlib.h>
#include "internal.h"

struct d3d9emu_context *d3d9emu_context_new(void)
{
    struct context *ctx = calloc(1, sizeof(*ctx));
    if (ctx) {
        ctx->nthreads = 1;
        ctx->share0 = BAND_PATTERN / 2;
    }
    return (struct d3d9emu_context *)ctx;
}

void d3d9emu_context_free(struct d3d9emu_context *c)
{
    struct context *ctx = (struct context *)c;
    if (!ctx) return;
    pool_free(ctx->pool);
    free(ctx->worker);
    if (ctx->lists) {
        free(ctx->lists->list[0]);
        free(ctx->lists->list[1]);
        free(ctx->lists);
    }
    free(ctx->pv);
    free(ctx->vary);
    free(ctx->in_block);
    free(ctx);
}

struct d3d9emu_state *d3d9emu_context_state(struct d3d9emu_context *c)
{
    return &((struct context *)c)->state;
}

struct d3d9emu_stats *d3d9emu_context_stats(struct d3d9emu_context *c)
{
    return &((struct context *)c)->stats;
}

struct d3d9emu_error *d3d9emu_context_error(struct d3d9emu_context *c)
{
    return &((struct context *)c)->error;
}

/* Room for n transformed vertices (+ their varyings) and n fetched inputs. Returns 0 on
 * allocation failure, leaving the old buffers intact. */
int ctx_reserve_vertices(struct context *ctx, size_t n)
{
    if (n <= ctx->cap_vertices) return 1;
    size_t cap = ctx->cap_vertices ? ctx->cap_vertices : 1024;
    while (cap < n) cap *= 2;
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
    free(ctx->pv);
    free(ctx->vary);
    free(ctx->in_block);
    ctx->pv = pv;
    ctx->vary = vary;
    ctx->in_block = block;
    float (*f4)[4] = block;
    ctx->in.pos = f4;
    ctx->in.normal = f4 + cap;
    ctx->in.color0 = f4 + 2 * cap;
    ctx->in.color1 = f4 + 3 * cap;
    ctx->in.psize = (float *)(f4 + 4 * cap);
    ctx->cap_vertices = cap;
    return 1;
}

/* Fill the rectangle [x0, x1) x [y0, y1) of a surface with a 16- or 32-bit value, leaving the
 * bits in keep (32-bit surfaces) as they were: Clear's inner loop. Python has checked the
 * rectangle against the surface. */
void d3d9emu_fill(uint8_t *base, int32_t pitch, uint32_t bpp, int32_t x0, int32_t y0, int32_t x1,
                  int32_t y1, uint32_t value, uint32_t keep)
{
    for (int32_t y = y0; y < y1; y++) {
        uint8_t *row = base + (size_t)y * (size_t)pitch;
        if (bpp == 2) {
            uint16_t *p = (uint16_t *)row + x0;
            for (int32_t x = 0; x < x1 - x0; x++) p[x] = (uint16_t)value;
        } else if (keep == 0) {
            uint32_t *p = (uint32_t *)row + x0;
            for (int32_t x = 0; x < x1 - x0; x++) p[x] = value;
        } else {
            uint32_t *p = (uint32_t *)row + x0;
            for (int32_t x = 0; x < x1 - x0; x++) p[x] = (p[x] & keep) | value;
        }
    }
}
