/* context.c - creation of a rasterizer context and its scratch memory. */
#include <stdlib.h>
#include "internal.h"

struct d3d9emu_context *d3d9emu_context_new(void)
{
    struct context *ctx = calloc(1, sizeof(*ctx));
    if (ctx) {
        ctx->nthreads = 1;
        for (int c = 0; c < 3; c++)
            ctx->learned[c][PHASE_FRONT] = ctx->learned[c][PHASE_RASTER] = SHARE_UNIT / 2;
        ctx->clear_split = -1;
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
    free_scratch(&ctx->vs);
    free_scratch(&ctx->worker_vs);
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
int reserve_scratch(struct scratch *vs, size_t n)
{
    if (n <= vs->cap) return 1;
    size_t cap = vs->cap ? vs->cap : 1024;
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
    return 1;
}

void free_scratch(struct scratch *vs)
{
    free(vs->pv);
    free(vs->vary);
    free(vs->in_block);
    memset(vs, 0, sizeof(*vs));
}

static void fill_rows(uint8_t *base, int32_t pitch, uint32_t bpp, int32_t x0, int32_t y0, int32_t x1,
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

struct fill_job {
    uint8_t *base;
    int32_t pitch;
    uint32_t bpp;
    int32_t x0, y0, x1, y1;
    uint32_t value, keep;
};

static void worker_fill(void *arg)
{
    const struct fill_job *j = arg;
    fill_rows(j->base, j->pitch, j->bpp, j->x0, j->y0, j->x1, j->y1, j->value, j->keep);
}

/* Fill the rectangle [x0, x1) x [y0, y1) of a surface with a 16- or 32-bit value, leaving the
 * bits in keep (32-bit surfaces) as they were: Clear's inner loop. Python has checked the
 * rectangle against the surface. Once draws are shared between threads, a large fill is too,
 * at the split row of the last frame's largest shared draw: each thread then finds the rows
 * it will draw in its own cache (taking them from the other core's cost a fifth of a
 * point_light frame, see bench/README.md). */
void d3d9emu_fill(struct d3d9emu_context *c, uint8_t *base, int32_t pitch, uint32_t bpp, int32_t x0,
                  int32_t y0, int32_t x1, int32_t y1, uint32_t value, uint32_t keep)
{
    struct context *ctx = (struct context *)c;
    ctx->clear_seen = 1;
    int32_t s = ctx->clear_split;
    if (ctx->pool && ctx->state.threads != 1 && s >= 0 &&
        (double)(x1 - x0) * (double)(y1 - y0) >= THREAD_MIN_AREA) {
        s = s < y0 ? y0 : s > y1 ? y1 : s;
        struct fill_job job = {base, pitch, bpp, x0, s, x1, y1, value, keep};
        pool_post(ctx->pool, worker_fill, &job);
        fill_rows(base, pitch, bpp, x0, y0, x1, s, value, keep);
        pool_wait(ctx->pool);
        ctx->stats.threaded_fills++;
        return;
    }
    fill_rows(base, pitch, bpp, x0, y0, x1, y1, value, keep);
}
