/* vertex_shader.c - the vertex shader stage, and the varyings of draws with shaders.
 *
 * Consumes: the elements the draw's linkage fetched (fetch.c, ext arrays of struct scratch),
 * the draw's snapshot (the program, its prologue values in this thread's register file).
 * Produces: what the fixed-function vertex stage produces - one struct pvert per vertex (clip
 * position from oPos, clip codes, projection, point size) and the draw's varyings - so clipping,
 * setup and the spans need not know a shader ran. Blocks of 16 vertices run through the VM
 * (shader_vm_exec.h): the fetched components are transposed into the input registers, the body
 * runs, and the outputs are read back per vertex as d3d9emu_link says (ref/linkage.py is the
 * definition): vs_1_x / vs_2_x colours saturated, unwritten outputs at their stage defaults.
 * A vertex's results depend on its own lane only, so any split of the vertices between threads
 * or blocks gives the same bits.
 * link_ff_vertices does the same for fixed-function vertex processing that feeds a pixel
 * shader: the fixed-function colours and fetched elements become the varyings it reads.
 */
#include "internal.h"

/* R1 for a value entering the VM: a denormal becomes a zero of the same sign (branch-free). */
static inline float flush_denormal(float x)
{
    uint32_t b;
    memcpy(&b, &x, 4);
    b &= 0x80000000u | (0u - (uint32_t)((b & 0x7f800000u) != 0));
    memcpy(&x, &b, 4);
    return x;
}

static inline float clamp_if(float x, int s)
{
    return s ? sat(x) : x;
}

/* A per-vertex value of lane l from the vertex shader's registers (kinds CONST, VS,
 * POINT_SIZE; check_shaders made sure of that). */
static inline float vs_value(const struct draw_state *d, const struct d3d9emu_vsrc *v, const float *regs, int l)
{
    float x;
    switch (v->kind) {
    case D3D9EMU_SRC_VS: x = clamp_if(regs[(size_t)v->index * D3D9EMU_VM_LANES + l], v->sat); break;
    case D3D9EMU_SRC_POINT_SIZE: x = d->point_size; break;
    default: x = v->value; break;
    }
    if (v->add >= 0) x += clamp_if(regs[(size_t)v->add * D3D9EMU_VM_LANES + l], v->sat);
    return x;
}

void shader_vertices(struct raster *r, struct scratch *vs, uint32_t k0, uint32_t k1)
{
    const struct draw_state *d = r->d;
    const struct d3d9emu_link *L = &d->link;
    const struct stage_draw *sd = &d->vs;
    float *regs = r->vsregs;
    const int nv = d->nv;
    uint32_t saved = vm_fp_enter();
    for (uint32_t i0 = k0; i0 < k1; i0 += D3D9EMU_VM_LANES) {
        const uint32_t cnt = k1 - i0 < D3D9EMU_VM_LANES ? k1 - i0 : D3D9EMU_VM_LANES;
        for (uint32_t k = 0; k < L->nvin; k++) {
            float *dst = regs + (size_t)L->vin_reg[k] * D3D9EMU_VM_LANES;
            const float (*src)[4] = ext_array(vs, L->vin_src[k] / 4u) + i0;
            const int c = L->vin_src[k] % 4u;
            for (uint32_t l = 0; l < cnt; l++) dst[l] = flush_denormal(src[l][c]);
        }
        if (L->vin_psize >= 0) {
            float *dst = regs + (size_t)L->vin_psize * D3D9EMU_VM_LANES;
            for (int l = 0; l < D3D9EMU_VM_LANES; l++) dst[l] = flush_denormal(d->point_size);
        }
        uint32_t killed = 0;
        sd->exec(sd->vm, &sd->u, regs, sd->vm->body, (1u << cnt) - 1, &killed);
        for (uint32_t l = 0; l < cnt; l++) {
            struct pvert *p = &vs->pv[i0 + l];
            for (int c = 0; c < 4; c++) p->clip[c] = (double)vs_value(d, &L->pos[c], regs, (int)l);
            p->code = clip_code(d, p->clip);
            if (p->code == 0) project_vertex(d, p);
            p->psize = vs_value(d, &L->psize, regs, (int)l);
            float *o = vs->vary + (size_t)(i0 + l) * nv;
            for (int j = 0; j < nv; j++) o[j] = vs_value(d, &L->vary[j], regs, (int)l);
        }
    }
    vm_fp_leave(saved);
    r->stats.shaded_vertices += k1 - k0;
}

/* The varyings of vertices [k0, k1) without a vertex shader: the fixed-function colours
 * (vertex.c left them in the ext block, 8 a vertex) and fetched elements, as the linkage says. */
void link_ff_vertices(const struct raster *r, struct scratch *vs, uint32_t k0, uint32_t k1)
{
    const struct draw_state *d = r->d;
    const struct d3d9emu_link *L = &d->link;
    const float *ffc = ext_array(vs, L->nfetch)[0];
    const int nv = d->nv;
    for (uint32_t i = k0; i < k1; i++) {
        float *o = vs->vary + (size_t)i * nv;
        for (int j = 0; j < nv; j++) {
            const struct d3d9emu_vsrc *v = &L->vary[j];
            float x;
            switch (v->kind) {
            case D3D9EMU_SRC_FF: x = ffc[(size_t)i * 8 + v->index]; break;
            case D3D9EMU_SRC_FETCH: x = ext_array(vs, (uint32_t)v->index / 4u)[i][v->index % 4]; break;
            case D3D9EMU_SRC_POINT_SIZE: x = d->point_size; break;
            default: x = v->value; break;
            }
            o[j] = clamp_if(x, v->sat);
        }
    }
}
