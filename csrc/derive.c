/* derive.c - the draw's snapshot of the device state (struct draw_state, internal.h).
 *
 * What every stage reads is computed here once per draw, in one readable place, in the order of
 * the reference device's DrawState (d3d9emu/ref/state.py): transforms, viewport and guard band,
 * raster rectangle, primitive state, fragment state, lighting, and which span functions draw
 * it. Each part is recomputed only when the state it is made from changed since the last draw
 * (compared against a copy), and a snapshot that a queued or deferred job still reads is never
 * changed: the draw derives into a free copy of it instead (derive.h).
 */
#include <stdlib.h>
#include "derive.h"

static void mat_mul_d(double out[4][4], const double a[4][4], const double b[4][4])
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] + a[i][3] * b[3][j];
}

static void mat_to_d(double out[4][4], const D3DMATRIX *m)
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) out[i][j] = m->m[i][j];
}

/* 3x3 minor of m without row r and column c. */
static double minor3(const double m[4][4], int r, int c)
{
    int rs[3], cs[3];
    for (int i = 0, k = 0; i < 4; i++) if (i != r) rs[k++] = i;
    for (int j = 0, k = 0; j < 4; j++) if (j != c) cs[k++] = j;
    const double (*a)[4] = m;
    return a[rs[0]][cs[0]] * (a[rs[1]][cs[1]] * a[rs[2]][cs[2]] - a[rs[1]][cs[2]] * a[rs[2]][cs[1]])
         - a[rs[0]][cs[1]] * (a[rs[1]][cs[0]] * a[rs[2]][cs[2]] - a[rs[1]][cs[2]] * a[rs[2]][cs[0]])
         + a[rs[0]][cs[2]] * (a[rs[1]][cs[0]] * a[rs[2]][cs[1]] - a[rs[1]][cs[1]] * a[rs[2]][cs[0]]);
}

/* Upper 3x3 of the 4x4 inverse transpose: the cofactors C[i][j] (i, j < 3) over det(m), which is
 * expanded along row 3. Singular: identity, as the affine case. */
static void normal_matrix_4x4(float out[3][3], const double m[4][4])
{
    double det = 0.0;
    for (int j = 0; j < 4; j++) det += ((3 + j) % 2 ? -1.0 : 1.0) * m[3][j] * minor3(m, 3, j);
    if (det == 0.0 || !isfinite(det)) {
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) out[i][j] = (i == j) ? 1.0f : 0.0f;
        return;
    }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) out[i][j] = (float)(((i + j) % 2 ? -1.0 : 1.0) * minor3(m, i, j) / det);
}

/* Inverse transpose of m for normals, its upper 3x3. Affine m (last column (0, 0, 0, 1)): the
 * 3x3 cofactors over their determinant; identity when that is singular (as DXVK). Otherwise the
 * full 4x4 inverse, whose upper 3x3 can send normals to zero: Wine visual.c lighting_test, "Lit
 * quad with non-affine matrix", is black on Windows with a light on (docs/behaviour.md §1.3). */
static void normal_matrix(float out[3][3], const double m[4][4])
{
    if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0) {
        normal_matrix_4x4(out, m);
        return;
    }
    double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    double c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    double c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    if (det == 0.0 || !isfinite(det)) {
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) out[i][j] = (i == j) ? 1.0f : 0.0f;
        return;
    }
    double id = 1.0 / det;
    /* The inverse transpose is the cofactor matrix divided by the determinant. */
    double cof[3][3] = {
        {c00, c01, c02},
        {m[0][2] * m[2][1] - m[0][1] * m[2][2], m[0][0] * m[2][2] - m[0][2] * m[2][0],
         m[0][1] * m[2][0] - m[0][0] * m[2][1]},
        {m[0][1] * m[1][2] - m[0][2] * m[1][1], m[0][2] * m[1][0] - m[0][0] * m[1][2],
         m[0][0] * m[1][1] - m[0][1] * m[1][0]},
    };
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) out[i][j] = (float)(cof[i][j] * id);
}

/* Transforms (docs/behaviour.md §1.3): WVP for positions in double, WV and its normal matrix
 * for lighting in float. */
static void derive_transforms(struct draw_state *d, const struct d3d9emu_state *s)
{
    double w[4][4], v[4][4], p[4][4], wv[4][4];
    mat_to_d(w, &s->world);
    mat_to_d(v, &s->view);
    mat_to_d(p, &s->projection);
    mat_mul_d(wv, w, v);
    mat_mul_d(d->wvp, wv, p);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) d->wv[i][j] = (float)wv[i][j];
    normal_matrix(d->normal_matrix, wv);
}

/* Viewport (docs/behaviour.md §1.5), the guard band in NDC and the raster rectangle. */
static void derive_viewport(struct draw_state *d, const struct d3d9emu_state *s)
{
    const D3DVIEWPORT9 *vp = &s->viewport;
    d->vx = vp->X;
    d->vy = vp->Y;
    d->vw = vp->Width;
    d->vh = vp->Height;
    d->minz = vp->MinZ;
    /* MaxZ <= MinZ draws as MaxZ = MinZ + 0.001 (DXVK's SetViewport; docs/behaviour.md §1.5) */
    d->maxz = vp->MaxZ > vp->MinZ ? vp->MaxZ : vp->MinZ + 0.001f;
    /* pre-transformed z outside [0, 1] is not clipped without a depth test: ZENABLE FALSE or
     * no depth surface (Wine visual.c zenable_test, docs/behaviour.md §6.5) */
    d->pt_zclip = s->rs[D3DRS_ZENABLE] != D3DZB_FALSE && s->target.depth != NULL;
    /* Guard band: screen coordinates within +-D3D9EMU_GUARD_BAND pixels, in NDC. */
    double gb = D3D9EMU_GUARD_BAND;
    d->gb_xlo = (-gb - d->vx) * 2.0 / d->vw - 1.0;
    d->gb_xhi = (gb - d->vx) * 2.0 / d->vw - 1.0;
    d->gb_ylo = 1.0 - (gb - d->vy) * 2.0 / d->vh;
    d->gb_yhi = 1.0 - (-gb - d->vy) * 2.0 / d->vh;

    /* Raster rectangle: viewport, clipped to the target (and the scissor rectangle). */
    int x0 = (int)vp->X, y0 = (int)vp->Y;
    int x1 = (int)(vp->X + vp->Width), y1 = (int)(vp->Y + vp->Height);
    if (x1 > (int)s->target.width) x1 = (int)s->target.width;
    if (y1 > (int)s->target.height) y1 = (int)s->target.height;
    if (s->target.depth) {   /* never write past a (too small) depth surface */
        if (x1 > (int)s->target.depth_width) x1 = (int)s->target.depth_width;
        if (y1 > (int)s->target.depth_height) y1 = (int)s->target.depth_height;
    }
    if (s->rs[D3DRS_SCISSORTESTENABLE]) {
        if (s->scissor.left > x0) x0 = s->scissor.left;
        if (s->scissor.top > y0) y0 = s->scissor.top;
        if (s->scissor.right < x1) x1 = s->scissor.right;
        if (s->scissor.bottom < y1) y1 = s->scissor.bottom;
    }
    /* an empty rectangle (a scissor that misses the viewport, top below bottom) is empty, never
     * inverted: every stage may then take ry1 - ry0 >= 0, and draw.c draws nothing */
    if (x1 < x0) x1 = x0;
    if (y1 < y0) y1 = y0;
    d->rx0 = x0; d->ry0 = y0; d->rx1 = x1; d->ry1 = y1;
}

/* What the fragment stage does (docs/behaviour.md §2.4-2.7). */
static void derive_fragment_state(struct frag_state *fs, const struct d3d9emu_state *s)
{
    const uint32_t *rs = s->rs;
    const struct d3d9emu_target *t = &s->target;

    memset(fs, 0, sizeof(*fs));
    fs->dclass = depth_format_class(t->depth ? t->depth_format : D3DFMT_UNKNOWN, &fs->zscale);
    /* D3DZB_USEW is treated as D3DZB_TRUE: d3d9emu has no w-buffer. */
    fs->ztest = rs[D3DRS_ZENABLE] != D3DZB_FALSE && fs->dclass != DEPTH_NONE;
    fs->zwrite = fs->ztest && rs[D3DRS_ZWRITEENABLE] != 0;
    /* stencil (docs/behaviour.md §2.10): only D24S8 has a stencil here */
    fs->stencil = rs[D3DRS_STENCILENABLE] != 0 && t->depth && t->depth_format == D3DFMT_D24S8;
    fs->two_sided = rs[D3DRS_TWOSIDEDSTENCILMODE] != 0;
    fs->sref = rs[D3DRS_STENCILREF] & 0xffu;
    fs->smask = rs[D3DRS_STENCILMASK] & 0xffu;
    fs->swmask = rs[D3DRS_STENCILWRITEMASK] & 0xffu;
    fs->sface[0] = (struct stencil_face){(int)rs[D3DRS_STENCILFUNC], (int)rs[D3DRS_STENCILFAIL],
                                         (int)rs[D3DRS_STENCILZFAIL], (int)rs[D3DRS_STENCILPASS]};
    fs->sface[1] = (struct stencil_face){(int)rs[D3DRS_CCW_STENCILFUNC], (int)rs[D3DRS_CCW_STENCILFAIL],
                                         (int)rs[D3DRS_CCW_STENCILZFAIL], (int)rs[D3DRS_CCW_STENCILPASS]};
    fs->zfunc = (int)rs[D3DRS_ZFUNC];
    fs->alphatest = rs[D3DRS_ALPHATESTENABLE] != 0 && rs[D3DRS_ALPHAFUNC] != D3DCMP_ALWAYS;
    fs->alphafunc = (int)rs[D3DRS_ALPHAFUNC];
    fs->alpharef = (int)(rs[D3DRS_ALPHAREF] & 0xff);
    fs->blend = rs[D3DRS_ALPHABLENDENABLE] != 0;
    fs->srcblend = (int)rs[D3DRS_SRCBLEND];
    fs->destblend = (int)rs[D3DRS_DESTBLEND];
    fs->blendop = (int)rs[D3DRS_BLENDOP];
    /* BOTHSRCALPHA / BOTHINVSRCALPHA set both factors and override DESTBLEND (docs/behaviour.md
     * §2.6). */
    if (fs->srcblend == D3DBLEND_BOTHSRCALPHA) {
        fs->srcblend = D3DBLEND_SRCALPHA;
        fs->destblend = D3DBLEND_INVSRCALPHA;
    } else if (fs->srcblend == D3DBLEND_BOTHINVSRCALPHA) {
        fs->srcblend = D3DBLEND_INVSRCALPHA;
        fs->destblend = D3DBLEND_SRCALPHA;
    }
    fs->sep_alpha = rs[D3DRS_SEPARATEALPHABLENDENABLE] != 0;
    if (fs->sep_alpha) {
        fs->srcblend_a = (int)rs[D3DRS_SRCBLENDALPHA];
        fs->destblend_a = (int)rs[D3DRS_DESTBLENDALPHA];
        fs->blendop_a = (int)rs[D3DRS_BLENDOPALPHA];
    } else {
        fs->srcblend_a = fs->srcblend;
        fs->destblend_a = fs->destblend;
        fs->blendop_a = fs->blendop;
    }
    uint32_t bf = rs[D3DRS_BLENDFACTOR];
    fs->blendfactor[0] = ((bf >> 16) & 0xff) / 255.0f;
    fs->blendfactor[1] = ((bf >> 8) & 0xff) / 255.0f;
    fs->blendfactor[2] = (bf & 0xff) / 255.0f;
    fs->blendfactor[3] = ((bf >> 24) & 0xff) / 255.0f;
    fs->dest_has_alpha = t->color_format == D3DFMT_A8R8G8B8;

    uint32_t wm = rs[D3DRS_COLORWRITEENABLE] & 0xf;
    fs->writemask = wm;
    uint32_t keep = 0;
    if (!(wm & D3DCOLORWRITEENABLE_RED)) keep |= 0x00ff0000u;
    if (!(wm & D3DCOLORWRITEENABLE_GREEN)) keep |= 0x0000ff00u;
    if (!(wm & D3DCOLORWRITEENABLE_BLUE)) keep |= 0x000000ffu;
    if (!(wm & D3DCOLORWRITEENABLE_ALPHA)) keep |= 0xff000000u;
    fs->keep_mask = keep;
    fs->flat = rs[D3DRS_SHADEMODE] == D3DSHADE_FLAT;
    fs->specular = rs[D3DRS_SPECULARENABLE] != 0;
}

/* Lighting (docs/behaviour.md §3) and the varyings the rasterizer interpolates. The prepared
 * lights (lighting_prepare, light.c) are recomputed when the view, the lights, the material, a
 * render state or the declaration changed (changed), and only for lit draws. */
static void derive_lighting(struct device *dev, struct draw_state *d, const struct d3d9emu_vdecl *decl,
                            int changed)
{
    const struct d3d9emu_state *s = &dev->state;
    d->lit = s->rs[D3DRS_LIGHTING] != 0 && !decl->pretransformed;
    /* D3DSHADE_PHONG lights per pixel (a d3d9emu extension; D3D9 drivers treat it as
     * Gouraud, docs/behaviour.md §2.3, which is what it does here when lighting is off). */
    d->phong = d->lit && s->rs[D3DRS_SHADEMODE] == D3DSHADE_PHONG;
    d->fold_specular = d->fs.specular && !d->phong;
    d->nv = 4;
    d->phong_c0 = d->phong_c1 = -1;
    if (changed) dev->lighting_fresh = 0;
    if (d->lit && !dev->lighting_fresh) {
        lighting_prepare(&d->lighting, s, decl);
        dev->lighting_fresh = 1;
    }
    if (d->phong) {
        int nv = PHONG_COLORS;
        if (d->lighting.uses_color[0]) { d->phong_c0 = nv; nv += 4; }
        if (d->lighting.uses_color[1]) { d->phong_c1 = nv; nv += 4; }
        d->nv = nv;
    }
}

/* ---- shaders ---- */

static int grow(void **p, size_t *cap, size_t n, size_t size)
{
    if (n <= *cap) return 1;
    void *q = realloc(*p, n * size);
    if (!q) return 0;
    *p = q;
    *cap = n;
    return 1;
}

static int vsrc_ok(const struct d3d9emu_vsrc *v, const struct d3d9emu_link *L, uint32_t vs_regs)
{
    switch (v->kind) {
    case D3D9EMU_SRC_CONST: case D3D9EMU_SRC_POINT_SIZE: break;
    case D3D9EMU_SRC_VS: if (v->index < 0 || (uint32_t)v->index >= vs_regs) return 0; break;
    case D3D9EMU_SRC_FF: if (v->index < 0 || v->index >= 8) return 0; break;
    case D3D9EMU_SRC_FETCH: if (v->index < 0 || (uint32_t)v->index / 4 >= L->nfetch) return 0; break;
    default: return 0;
    }
    return v->add < 0 || (v->kind != D3D9EMU_SRC_FETCH && v->kind != D3D9EMU_SRC_FF && (uint32_t)v->add < vs_regs);
}

static int shader_ok(const struct d3d9emu_shader *sh)
{
    const struct d3d9emu_vm *vm = sh->vm;
    if (!vm) return 0;
    for (uint32_t k = 0; k < sh->npro; k++)
        if (sh->pro_reg[k] >= vm->nregs) return 0;
    return sh->max_int < 65536 && sh->max_bool < 65536;
}

int check_shaders(const struct d3d9emu_state *s, const struct d3d9emu_vdecl *decl)
{
    const struct d3d9emu_link *L = s->link;
    if (!L) return 1;
    const struct d3d9emu_shader *vs = decl->pretransformed ? NULL : s->vs.shader, *ps = s->ps.shader;
    if ((vs && !shader_ok(vs)) || (ps && !shader_ok(ps))) return 0;
    const uint32_t vregs = vs ? vs->vm->nregs : 0, pregs = ps ? ps->vm->nregs : 0;
    if (L->nfetch > MAX_FETCH || L->nvin > ARRAY_LEN(L->vin_reg) || L->nv > MAXV || L->npin > ARRAY_LEN(L->pin))
        return 0;
    for (uint32_t j = 0; j < L->nfetch; j++)
        if (L->fetch[j] >= (int32_t)decl->num_elements) return 0;
    if (vs) {
        for (uint32_t k = 0; k < L->nvin; k++)
            if (L->vin_reg[k] >= vregs || L->vin_src[k] / 4u >= L->nfetch) return 0;
        if (L->vin_psize >= 0 && (uint32_t)L->vin_psize >= vregs) return 0;
        for (int c = 0; c < 4; c++)
            if (!vsrc_ok(&L->pos[c], L, vregs)) return 0;
        if (!vsrc_ok(&L->psize, L, vregs)) return 0;
    }
    for (uint32_t j = 0; j < L->nv; j++) {
        const struct d3d9emu_vsrc *v = &L->vary[j];
        if (!vsrc_ok(v, L, vregs)) return 0;
        /* without a vertex shader the varyings come from the fixed-function stage */
        if (!vs && (v->kind == D3D9EMU_SRC_VS || v->add >= 0)) return 0;
        if (vs && v->kind == D3D9EMU_SRC_FF) return 0;
    }
    if (ps) {
        for (uint32_t k = 0; k < L->npin; k++) {
            const struct d3d9emu_psrc *p = &L->pin[k];
            if (p->reg >= pregs || p->kind > D3D9EMU_PIN_FACE) return 0;
            if (p->kind == D3D9EMU_PIN_VARYING && (p->index < 0 || (uint32_t)p->index >= L->nv)) return 0;
        }
        for (int c = 0; c < 4; c++)
            if (L->color[c] >= 0 && (uint32_t)L->color[c] >= pregs) return 0;
        if (L->depth >= 0 && (uint32_t)L->depth >= pregs) return 0;
    } else if (L->nv < 4) {
        return 0;                    /* the fixed-function pixel stage reads varyings 0-3 */
    }
    return 1;
}

/* One shader stage of the draw: the constants the program reads copied into the snapshot
 * (the shader's def/defi/defb values over the device's), the prologue run, its results kept
 * (docs/shader-vm.md). which: 0 vertex, 1 pixel. Returns 0 without memory. */
static int derive_stage(struct device *dev, struct draw_state *d, struct stage_draw *sd, const struct d3d9emu_stage *st,
                        int which)
{
    const struct d3d9emu_shader *sh = st->shader;
    const struct d3d9emu_vm *vm = sh->vm;
    struct stage_store *ss = &dev->store[d->slot][which];
    struct d3d9emu_vm_uniforms u = {st->f, st->nf, NULL, 0, NULL, 0};
    if (sh->relative) {
        if (!grow((void **)&ss->f, &ss->nf, (size_t)st->nf * 4 + 4, sizeof(float))) return 0;
        memcpy(ss->f, st->f, (size_t)st->nf * 4 * sizeof(float));
        for (uint32_t k = 0; k < sh->ndef_f; k++)
            if (sh->def_f_reg[k] < st->nf) memcpy(ss->f + 4 * (size_t)sh->def_f_reg[k], sh->def_f + 4 * k, 16);
        u.f = ss->f;
    }
    const uint32_t ni = (uint32_t)(sh->max_int + 1), nb = (uint32_t)(sh->max_bool + 1);
    if (!grow((void **)&ss->i, &ss->ni, (size_t)ni * 4 + 4, sizeof(int32_t))) return 0;
    if (!grow((void **)&ss->b, &ss->nb, (size_t)nb + 1, sizeof(uint32_t))) return 0;
    for (uint32_t k = 0; k < ni; k++)
        for (int c = 0; c < 4; c++) ss->i[4 * k + c] = k < st->ni ? st->i[4 * k + c] : 0;
    for (uint32_t k = 0; k < sh->ndef_i; k++)
        if (sh->def_i_reg[k] < ni) memcpy(ss->i + 4 * (size_t)sh->def_i_reg[k], sh->def_i + 4 * k, 16);
    for (uint32_t k = 0; k < nb; k++) ss->b[k] = k < st->nb && st->b[k] != 0;
    for (uint32_t k = 0; k < sh->ndef_b; k++)
        if (sh->def_b_reg[k] < nb) ss->b[sh->def_b_reg[k]] = sh->def_b[k] != 0;
    u.i = ss->i;
    u.ni = ni;
    u.b = ss->b;
    u.nb = nb;
    sd->vm = vm;
    sd->exec = d->options & D3D9EMU_OPT_NO_SIMD ? d3d9emu_vm_exec_portable : d3d9emu_vm_exec_native;
    if (!grow((void **)&ss->pro, &ss->npro, (size_t)sh->npro + 1, sizeof(float))) return 0;
    if (vm->body) {
        /* the prologue: once per draw, here */
        const size_t bytes = (size_t)D3D9EMU_VM_MAX_REGS * D3D9EMU_VM_LANES * sizeof(float);
        if (!dev->vm_scratch) dev->vm_scratch = aligned_alloc(64, bytes);
        if (!dev->vm_scratch) return 0;
        float *regs = dev->vm_scratch;
        memset(regs, 0, (size_t)vm->nregs * D3D9EMU_VM_LANES * sizeof(float));
        uint32_t killed = 0, saved = vm_fp_enter();
        sd->exec(vm, &u, regs, 0, (1u << D3D9EMU_VM_LANES) - 1, &killed);
        vm_fp_leave(saved);
        for (uint32_t k = 0; k < sh->npro; k++) ss->pro[k] = regs[(size_t)sh->pro_reg[k] * D3D9EMU_VM_LANES];
    }
    sd->npro = vm->body ? sh->npro : 0;
    sd->pro_reg = sh->pro_reg;
    sd->pro_val = ss->pro;
    /* the body reads the snapshot's copies only: the device's float file when relative */
    if (!sh->relative) {
        u.f = NULL;
        u.nf = 0;
    }
    sd->u = u;
    return 1;
}

/* The shaders of a draw (docs/shader-vm.md): the linkage Python made for it, and each stage
 * that runs a program. Returns 0 without memory. */
static int derive_shaders(struct device *dev, struct draw_state *d, const struct d3d9emu_vdecl *decl)
{
    const struct d3d9emu_state *s = &dev->state;
    d->link_on = s->link != NULL;
    d->vs_on = d->ps_on = 0;
    d->flat_mask = ~(uint64_t)0;
    if (!d->link_on) return 1;
    d->link = *s->link;
    d->vs_on = s->vs.shader != NULL && !decl->pretransformed;
    d->ps_on = s->ps.shader != NULL;
    d->nv = (int)d->link.nv;
    d->flat_mask = d->link.flat_mask;
    /* a pixel shader replaces the per-pixel lighting; a linkage forms the fixed-function
     * colour itself */
    d->phong = 0;
    d->fold_specular = 0;
    d->phong_c0 = d->phong_c1 = -1;
    if (d->vs_on && !derive_stage(dev, d, &d->vs, &s->vs, 0)) return 0;
    if (d->ps_on && !derive_stage(dev, d, &d->ps, &s->ps, 1)) return 0;
    return 1;
}

/* The snapshot to derive this draw into: the current one, unless a job holds it - then a free
 * slot, starting from a copy of it (the parts that did not change are kept, not recomputed). */
static struct draw_state *writable_snapshot(struct device *dev)
{
    struct draw_state *cur = dev->cur;
    if (cur && atomic_load_explicit(&cur->holds, memory_order_acquire) == 0) return cur;
    for (int i = 0; i < DRAW_STATES; i++) {
        struct draw_state *d = dev->slot[i];
        if (!d) {
            d = dev->slot[i] = calloc(1, sizeof(*d));   /* holds 0 */
            if (!d) return NULL;
            d->slot = i;
        }
        if (d == cur || atomic_load_explicit(&d->holds, memory_order_acquire) != 0) continue;
        if (cur) memcpy(d, cur, sizeof(*d));
        d->slot = i;
        atomic_store_explicit(&d->holds, 0, memory_order_relaxed);
        dev->cur = d;
        return d;
    }
    return NULL;
}

/* The per-draw derived state. Each part is recomputed only when the state it is made from
 * changed since the last draw (compared against a copy), so a run of draws that change only
 * the world matrix - the textbook loop - costs a few comparisons plus the matrix products. */
struct draw_state *derive_state(struct device *dev, const struct d3d9emu_vdecl *decl)
{
    struct draw_state *d = writable_snapshot(dev);
    if (!d) return NULL;
    const struct d3d9emu_state *s = &dev->state, *o = &dev->last;
    const int all = !dev->cached;
    const int matrices = all || memcmp(&s->world, &o->world, 3 * sizeof(D3DMATRIX)) != 0;
    const int view = all || memcmp(&s->view, &o->view, sizeof(D3DMATRIX)) != 0;
    const int rs = all || memcmp(s->rs, o->rs, sizeof(s->rs)) != 0 || s->options != o->options;
    const int frame = all || memcmp(&s->viewport, &o->viewport, sizeof(s->viewport)) != 0 ||
                      memcmp(&s->scissor, &o->scissor, sizeof(s->scissor)) != 0 ||
                      memcmp(&s->target, &o->target, sizeof(s->target)) != 0;
    const int lights = all || memcmp(&s->material, &o->material, sizeof(s->material)) != 0 ||
                       s->num_lights != o->num_lights ||
                       memcmp(s->lights, o->lights, s->num_lights * sizeof(D3DLIGHT9)) != 0;

    if (matrices) derive_transforms(d, s);
    if (frame || rs) {
        derive_viewport(d, s);
        derive_fragment_state(&d->fs, s);
        d->cull = (int)s->rs[D3DRS_CULLMODE];
        d->fill = (int)s->rs[D3DRS_FILLMODE];
        d->last_pixel = s->rs[D3DRS_LASTPIXEL] != 0;
        d->point_size = state_float(s, D3DRS_POINTSIZE);
        d->point_min = state_float(s, D3DRS_POINTSIZE_MIN);
        d->point_max = state_float(s, D3DRS_POINTSIZE_MAX);
        d->target = s->target;
        d->options = s->options;
    }
    derive_lighting(dev, d, decl, view || lights || rs || decl != dev->last_decl);
    if (!derive_shaders(dev, d, decl)) return NULL;
    /* the span functions for these states (fragment.c) */
    d->span = choose_span(d, &d->small);
    memcpy(&dev->last, s, sizeof(*s));
    dev->last_decl = decl;
    dev->cached = 1;
    return d;
}

void device_free(struct device *dev)
{
    for (int i = 0; i < DRAW_STATES; i++) {
        free(dev->slot[i]);
        for (int w = 0; w < 2; w++) {
            struct stage_store *ss = &dev->store[i][w];
            free(ss->f);
            free(ss->i);
            free(ss->b);
            free(ss->pro);
        }
    }
    memset(dev->store, 0, sizeof(dev->store));
    free(dev->vm_scratch);
    dev->vm_scratch = NULL;
    memset(dev->slot, 0, sizeof(dev->slot));
    dev->cur = NULL;
}

