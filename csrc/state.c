/* state.c - the device state after creation or Reset: every render state's D3D9 default.
 *
 * One table, the only place the defaults live (spec digest §4; DXVK ResetState for the states
 * the digest does not list). Float states hold the bits of their float value, as in D3D9.
 */
#include "internal.h"

static uint32_t f2dw(float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    return u;
}

static void identity(D3DMATRIX *m)
{
    memset(m, 0, sizeof(*m));
    for (int i = 0; i < 4; i++) m->m[i][i] = 1.0f;
}

void d3d9emu_state_reset(struct d3d9emu_state *s, uint32_t zenable, uint32_t width, uint32_t height)
{
    struct { int rs; uint32_t value; } defaults[] = {
        {D3DRS_ZENABLE, zenable},
        {D3DRS_FILLMODE, D3DFILL_SOLID},
        {D3DRS_SHADEMODE, D3DSHADE_GOURAUD},
        {D3DRS_ZWRITEENABLE, 1},
        {D3DRS_ALPHATESTENABLE, 0},
        {D3DRS_LASTPIXEL, 1},
        {D3DRS_SRCBLEND, D3DBLEND_ONE},
        {D3DRS_DESTBLEND, D3DBLEND_ZERO},
        {D3DRS_CULLMODE, D3DCULL_CCW},
        {D3DRS_ZFUNC, D3DCMP_LESSEQUAL},
        {D3DRS_ALPHAREF, 0},
        {D3DRS_ALPHAFUNC, D3DCMP_ALWAYS},
        {D3DRS_DITHERENABLE, 0},
        {D3DRS_ALPHABLENDENABLE, 0},
        {D3DRS_FOGENABLE, 0},
        {D3DRS_SPECULARENABLE, 0},
        {D3DRS_FOGCOLOR, 0},
        {D3DRS_FOGTABLEMODE, D3DFOG_NONE},
        {D3DRS_FOGSTART, f2dw(0.0f)},
        {D3DRS_FOGEND, f2dw(1.0f)},
        {D3DRS_FOGDENSITY, f2dw(1.0f)},
        {D3DRS_RANGEFOGENABLE, 0},
        {D3DRS_STENCILENABLE, 0},
        {D3DRS_STENCILFAIL, D3DSTENCILOP_KEEP},
        {D3DRS_STENCILZFAIL, D3DSTENCILOP_KEEP},
        {D3DRS_STENCILPASS, D3DSTENCILOP_KEEP},
        {D3DRS_STENCILFUNC, D3DCMP_ALWAYS},
        {D3DRS_STENCILREF, 0},
        {D3DRS_STENCILMASK, 0xffffffffu},
        {D3DRS_STENCILWRITEMASK, 0xffffffffu},
        {D3DRS_TEXTUREFACTOR, 0xffffffffu},
        {D3DRS_CLIPPING, 1},
        {D3DRS_LIGHTING, 1},
        {D3DRS_AMBIENT, 0},
        {D3DRS_FOGVERTEXMODE, D3DFOG_NONE},
        {D3DRS_COLORVERTEX, 1},
        {D3DRS_LOCALVIEWER, 1},
        {D3DRS_NORMALIZENORMALS, 0},
        {D3DRS_DIFFUSEMATERIALSOURCE, D3DMCS_COLOR1},
        {D3DRS_SPECULARMATERIALSOURCE, D3DMCS_COLOR2},
        {D3DRS_AMBIENTMATERIALSOURCE, D3DMCS_MATERIAL},
        {D3DRS_EMISSIVEMATERIALSOURCE, D3DMCS_MATERIAL},
        {D3DRS_VERTEXBLEND, D3DVBF_DISABLE},
        {D3DRS_CLIPPLANEENABLE, 0},
        {D3DRS_POINTSIZE, f2dw(1.0f)},
        {D3DRS_POINTSIZE_MIN, f2dw(1.0f)},
        {D3DRS_POINTSPRITEENABLE, 0},
        {D3DRS_POINTSCALEENABLE, 0},
        {D3DRS_POINTSCALE_A, f2dw(1.0f)},
        {D3DRS_POINTSCALE_B, f2dw(0.0f)},
        {D3DRS_POINTSCALE_C, f2dw(0.0f)},
        {D3DRS_MULTISAMPLEANTIALIAS, 1},
        {D3DRS_MULTISAMPLEMASK, 0xffffffffu},
        {D3DRS_PATCHEDGESTYLE, D3DPATCHEDGE_DISCRETE},
        {D3DRS_DEBUGMONITORTOKEN, 0xbaadcafeu},
        {D3DRS_POINTSIZE_MAX, f2dw((float)D3D9EMU_MAX_POINT_SIZE)},
        {D3DRS_INDEXEDVERTEXBLENDENABLE, 0},
        {D3DRS_COLORWRITEENABLE, 0xf},
        {D3DRS_TWEENFACTOR, f2dw(0.0f)},
        {D3DRS_BLENDOP, D3DBLENDOP_ADD},
        {D3DRS_POSITIONDEGREE, D3DDEGREE_CUBIC},
        {D3DRS_NORMALDEGREE, D3DDEGREE_LINEAR},
        {D3DRS_SCISSORTESTENABLE, 0},
        {D3DRS_SLOPESCALEDEPTHBIAS, f2dw(0.0f)},
        {D3DRS_ANTIALIASEDLINEENABLE, 0},
        {D3DRS_MINTESSELLATIONLEVEL, f2dw(1.0f)},
        {D3DRS_MAXTESSELLATIONLEVEL, f2dw(1.0f)},
        {D3DRS_ADAPTIVETESS_X, f2dw(0.0f)},
        {D3DRS_ADAPTIVETESS_Y, f2dw(0.0f)},
        {D3DRS_ADAPTIVETESS_Z, f2dw(1.0f)},
        {D3DRS_ADAPTIVETESS_W, f2dw(0.0f)},
        {D3DRS_ENABLEADAPTIVETESSELLATION, 0},
        {D3DRS_TWOSIDEDSTENCILMODE, 0},
        {D3DRS_CCW_STENCILFAIL, D3DSTENCILOP_KEEP},
        {D3DRS_CCW_STENCILZFAIL, D3DSTENCILOP_KEEP},
        {D3DRS_CCW_STENCILPASS, D3DSTENCILOP_KEEP},
        {D3DRS_CCW_STENCILFUNC, D3DCMP_ALWAYS},
        {D3DRS_COLORWRITEENABLE1, 0xf},
        {D3DRS_COLORWRITEENABLE2, 0xf},
        {D3DRS_COLORWRITEENABLE3, 0xf},
        {D3DRS_BLENDFACTOR, 0xffffffffu},
        {D3DRS_SRGBWRITEENABLE, 0},
        {D3DRS_DEPTHBIAS, f2dw(0.0f)},
        {D3DRS_SEPARATEALPHABLENDENABLE, 0},
        {D3DRS_SRCBLENDALPHA, D3DBLEND_ONE},
        {D3DRS_DESTBLENDALPHA, D3DBLEND_ZERO},
        {D3DRS_BLENDOPALPHA, D3DBLENDOP_ADD},
    };
    uint32_t options = s->options, threads = s->threads;
    struct d3d9emu_target target = s->target;
    memset(s, 0, sizeof(*s));
    s->options = options;
    s->threads = threads;
    s->target = target;
    for (size_t i = 0; i < sizeof(defaults) / sizeof(defaults[0]); i++)
        s->rs[defaults[i].rs] = defaults[i].value;
    identity(&s->world);
    identity(&s->view);
    identity(&s->projection);
    s->viewport.Width = width;
    s->viewport.Height = height;
    s->viewport.MaxZ = 1.0f;
    s->scissor.right = (LONG)width;
    s->scissor.bottom = (LONG)height;
}

/* Whether a render state is a D3DRENDERSTATETYPE value (the D3D9 SDK list). */
int d3d9emu_render_state_known(uint32_t rs)
{
    static const uint16_t known[] = {
        7, 8, 9, 14, 15, 16, 19, 20, 22, 23, 24, 25, 26, 27, 28, 29, 34, 35, 36, 37, 38, 48, 52,
        53, 54, 55, 56, 57, 58, 59, 60, 128, 129, 130, 131, 132, 133, 134, 135, 136, 137, 139,
        140, 141, 142, 143, 145, 146, 147, 148, 151, 152, 154, 155, 156, 157, 158, 159, 160, 161,
        162, 163, 165, 166, 167, 168, 170, 171, 172, 173, 174, 175, 176, 178, 179, 180, 181, 182,
        183, 184, 185, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 198, 199, 200, 201, 202,
        203, 204, 205, 206, 207, 208, 209,
    };
    for (size_t i = 0; i < sizeof(known) / sizeof(known[0]); i++)
        if (known[i] == rs) return 1;
    return 0;
}
