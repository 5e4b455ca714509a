/* driver.c - the two-thread paths of csrc/ under ThreadSanitizer, without Python (the
 * interpreter is not built for TSan). Built and run by tools/tsan.sh.
 *
 * One context draws, for ROUNDS rounds: large screen-space triangle lists (shared by rows,
 * deferred), indexed meshes small enough for the queue (queue.c) and drawn beside it, a
 * full-screen strip (transformed here, rows shared), clears and read-backs shared by rows,
 * thread counts switched between draws; contexts are created and freed, so the worker pool
 * starts and stops. Each round's frame is compared with the same round drawn on one thread:
 * the frames must be bit-identical. Exit 0 when all are. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "d3d9emu.h"

#define W 320
#define H 240
#define PITCH (W * 4)
#define ROUNDS 3

struct vtx { float x, y, z, rhw; uint32_t color; };

static uint8_t *color_mem, *depth_mem;

static void bind(struct d3d9emu_context *ctx, uint32_t threads)
{
    struct d3d9emu_state *s = d3d9emu_context_state(ctx);
    d3d9emu_state_reset(s, 1, W, H);
    s->target.color = color_mem;
    s->target.color_pitch = PITCH;
    s->target.color_format = D3DFMT_A8R8G8B8;
    s->target.width = W;
    s->target.height = H;
    s->target.depth = depth_mem;
    s->target.depth_pitch = PITCH;
    s->target.depth_format = D3DFMT_D24S8;
    s->target.depth_width = W;
    s->target.depth_height = H;
    s->viewport.X = s->viewport.Y = 0;
    s->viewport.Width = W;
    s->viewport.Height = H;
    s->viewport.MinZ = 0.0f;
    s->viewport.MaxZ = 1.0f;
    s->scissor.left = s->scissor.top = 0;
    s->scissor.right = W;
    s->scissor.bottom = H;
    s->rs[D3DRS_CULLMODE] = D3DCULL_NONE;
    s->threads = threads;
}

static void make_decl(struct d3d9emu_vdecl *d)
{
    memset(d, 0, sizeof(*d));
    d->num_elements = 2;
    d->elements[0] = (D3DVERTEXELEMENT9){0, 0, D3DDECLTYPE_FLOAT4, 0, D3DDECLUSAGE_POSITIONT, 0};
    d->elements[1] = (D3DVERTEXELEMENT9){0, 16, D3DDECLTYPE_D3DCOLOR, 0, D3DDECLUSAGE_COLOR, 0};
    d->position = 0;
    d->pretransformed = 1;
    d->normal = d->psize = -1;
    d->color[0] = 1;
    d->color[1] = -1;
    for (int i = 0; i < 8; i++) d->texcoord[i] = -1;
}

static uint32_t rng_state;
static float frand(float lo, float hi)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(rng_state >> 8) / 16777216.0f;
}

static int draw(struct d3d9emu_context *ctx, const struct d3d9emu_vdecl *decl, const struct vtx *v, uint32_t nv,
                uint32_t type, uint32_t prims, const void *idx, uint32_t isize)
{
    struct d3d9emu_draw d;
    memset(&d, 0, sizeof(d));
    d.primitive_type = type;
    d.primitive_count = prims;
    d.vertex_limit = nv;
    d.index_size = isize;
    d.indices = idx;
    d.decl = decl;
    d.streams[0].data = (const uint8_t *)v;
    d.streams[0].stride = sizeof(struct vtx);
    d.streams[0].size = nv * sizeof(struct vtx);
    return (int)d3d9emu_draw(ctx, &d);
}

/* One round's scene; the frame's RGBA (read back through the shared path) into out. */
static int scene(struct d3d9emu_context *ctx, const struct d3d9emu_vdecl *decl, uint32_t seed, uint8_t *out)
{
    struct d3d9emu_state *s = d3d9emu_context_state(ctx);
    int bad = 0;
    d3d9emu_fill(ctx, color_mem, PITCH, 4, 0, 0, W, H, 0xff000000u, 0);
    bad |= d3d9emu_clear_depth(ctx, depth_mem, PITCH, D3DFMT_D24S8, 0, 0, W, H, D3DCLEAR_ZBUFFER, 1.0, 0) != 0;
    rng_state = seed;
    /* a large list: shared by rows, deferred */
    const uint32_t big = 4500;
    struct vtx *v = malloc(3 * big * sizeof(*v));
    for (uint32_t i = 0; i < 3 * big; i++)
        v[i] = (struct vtx){frand(-40, W + 40), frand(-40, H + 40), frand(0, 1), 1.0f,
                            0xff000000u | (rng_state & 0xffffffu)};
    bad |= draw(ctx, decl, v, 3 * big, D3DPT_TRIANGLELIST, big, NULL, 0);
    /* small meshes: queued, or drawn beside the queue */
    uint16_t *idx = malloc(3 * 2000 * sizeof(*idx));
    for (int m = 0; m < 4; m++) {
        for (uint32_t i = 0; i < 3 * 2000; i++) idx[i] = (uint16_t)((i * 7 + (uint32_t)m) % (3 * big));
        bad |= draw(ctx, decl, v, 3 * big, D3DPT_TRIANGLELIST, 2000, idx, 2);
        s->world.m[0][0] = 1.0f + (float)m;    /* state changes while jobs hold their snapshot */
        s->rs[D3DRS_ZFUNC] = m & 1 ? D3DCMP_LESS : D3DCMP_LESSEQUAL;
    }
    /* a full-screen strip: transformed here, rows shared */
    struct vtx quad[4] = {{0, 0, 0.5f, 1, 0xff00ff00u}, {W, 0, 0.5f, 1, 0xff0000ffu},
                          {0, H, 0.5f, 1, 0xffff0000u}, {W, H, 0.5f, 1, 0xffffffffu}};
    s->rs[D3DRS_ALPHABLENDENABLE] = 1;
    s->rs[D3DRS_SRCBLEND] = D3DBLEND_SRCALPHA;
    s->rs[D3DRS_DESTBLEND] = D3DBLEND_INVSRCALPHA;
    bad |= draw(ctx, decl, quad, 4, D3DPT_TRIANGLESTRIP, 2, NULL, 0);
    s->rs[D3DRS_ALPHABLENDENABLE] = 0;
    /* an empty scissor: nothing */
    s->rs[D3DRS_SCISSORTESTENABLE] = 1;
    s->scissor.top = 200;
    s->scissor.bottom = 10;
    bad |= draw(ctx, decl, v, 3 * big, D3DPT_TRIANGLELIST, big, NULL, 0);
    s->rs[D3DRS_SCISSORTESTENABLE] = 0;
    d3d9emu_read_rgba(ctx, color_mem, PITCH, W, H, D3DFMT_A8R8G8B8, out);
    free(idx);
    free(v);
    return bad;
}

int main(void)
{
    color_mem = calloc(1, PITCH * H);
    depth_mem = calloc(1, PITCH * H);
    uint8_t *one = malloc(W * H * 4), *two = malloc(W * H * 4);
    struct d3d9emu_vdecl decl;
    make_decl(&decl);
    int failures = 0;
    for (int round = 0; round < ROUNDS; round++) {
        struct d3d9emu_context *c1 = d3d9emu_context_new();
        bind(c1, 1);
        failures += scene(c1, &decl, 1000u + (uint32_t)round, one);
        d3d9emu_context_free(c1);
        struct d3d9emu_context *c2 = d3d9emu_context_new();   /* a new pool each round */
        bind(c2, 2);
        for (int again = 0; again < 3; again++) {
            failures += scene(c2, &decl, 1000u + (uint32_t)round, two);
            if (memcmp(one, two, W * H * 4) != 0) {
                fprintf(stderr, "round %d pass %d: the two-thread frame differs from one thread's\n", round, again);
                failures++;
            }
        }
        d3d9emu_context_state(c2)->threads = 1;    /* switched between draws */
        failures += scene(c2, &decl, 1000u + (uint32_t)round, two);
        failures += memcmp(one, two, W * H * 4) != 0;
        d3d9emu_context_free(c2);
    }
    const struct d3d9emu_stats *st = NULL;
    (void)st;
    printf("%s: %d rounds, %d failures\n", failures ? "FAIL" : "ok", ROUNDS, failures);
    free(one);
    free(two);
    free(color_mem);
    free(depth_mem);
    return failures != 0;
}
