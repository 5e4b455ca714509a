/* fetch.c - decode vertex inputs from the streams through a declaration.
 *
 * Consumes: the draw's streams and declaration, a contiguous run of vertex numbers
 * [first, first + n) that Python and draw.c have checked against every stream's size.
 * Produces: one float4 per vertex for each input the fixed-function pipeline reads, with the
 * D3DDECLTYPE expansion of docs/behaviour.md §6.2 (missing components default to 0, 0, 0, 1).
 */
#include "internal.h"

static float half_to_float(uint16_t h)
{
    uint32_t sign = (uint32_t)(h >> 15) << 31;
    uint32_t exp = (h >> 10) & 0x1f;
    uint32_t man = h & 0x3ff;
    uint32_t bits;
    if (exp == 0) {
        if (man == 0) {
            bits = sign;
        } else {                       /* subnormal half: renormalise */
            int e = -1;
            do { man <<= 1; e++; } while (!(man & 0x400));
            man &= 0x3ff;
            bits = sign | ((uint32_t)(127 - 15 - e) << 23) | (man << 13);
        }
    } else if (exp == 31) {
        bits = sign | 0x7f800000u | (man << 13);
    } else {
        bits = sign | ((exp + 127 - 15) << 23) | (man << 13);
    }
    float f;
    memcpy(&f, &bits, 4);
    return f;
}

static void decode(uint32_t type, const uint8_t *p, float out[4])
{
    float f[4];
    int16_t s[4];
    uint16_t u[4];
    uint32_t dw;
    out[0] = 0.0f; out[1] = 0.0f; out[2] = 0.0f; out[3] = 1.0f;
    switch (type) {
    case D3DDECLTYPE_FLOAT1: memcpy(f, p, 4); out[0] = f[0]; break;
    case D3DDECLTYPE_FLOAT2: memcpy(f, p, 8); out[0] = f[0]; out[1] = f[1]; break;
    case D3DDECLTYPE_FLOAT3: memcpy(f, p, 12); out[0] = f[0]; out[1] = f[1]; out[2] = f[2]; break;
    case D3DDECLTYPE_FLOAT4: memcpy(out, p, 16); break;
    case D3DDECLTYPE_D3DCOLOR:         /* bytes B, G, R, A -> (R, G, B, A) */
        out[0] = p[2] / 255.0f; out[1] = p[1] / 255.0f; out[2] = p[0] / 255.0f; out[3] = p[3] / 255.0f;
        break;
    case D3DDECLTYPE_UBYTE4:
        for (int i = 0; i < 4; i++) out[i] = (float)p[i];
        break;
    case D3DDECLTYPE_UBYTE4N:
        for (int i = 0; i < 4; i++) out[i] = p[i] / 255.0f;
        break;
    case D3DDECLTYPE_SHORT2:
        memcpy(s, p, 4); out[0] = s[0]; out[1] = s[1]; break;
    case D3DDECLTYPE_SHORT4:
        memcpy(s, p, 8); for (int i = 0; i < 4; i++) out[i] = s[i]; break;
    case D3DDECLTYPE_SHORT2N:
        memcpy(s, p, 4); out[0] = s[0] / 32767.0f; out[1] = s[1] / 32767.0f; break;
    case D3DDECLTYPE_SHORT4N:
        memcpy(s, p, 8); for (int i = 0; i < 4; i++) out[i] = s[i] / 32767.0f; break;
    case D3DDECLTYPE_USHORT2N:
        memcpy(u, p, 4); out[0] = u[0] / 65535.0f; out[1] = u[1] / 65535.0f; break;
    case D3DDECLTYPE_USHORT4N:
        memcpy(u, p, 8); for (int i = 0; i < 4; i++) out[i] = u[i] / 65535.0f; break;
    case D3DDECLTYPE_UDEC3:
        memcpy(&dw, p, 4);
        out[0] = (float)(dw & 0x3ff); out[1] = (float)((dw >> 10) & 0x3ff); out[2] = (float)((dw >> 20) & 0x3ff);
        break;
    case D3DDECLTYPE_DEC3N:
        memcpy(&dw, p, 4);
        for (int i = 0; i < 3; i++) {
            int32_t v = (int32_t)((dw >> (10 * i)) & 0x3ff);
            if (v & 0x200) v -= 0x400;     /* sign-extend the 10-bit field */
            out[i] = v / 511.0f;
        }
        break;
    case D3DDECLTYPE_FLOAT16_2:
        memcpy(u, p, 4); out[0] = half_to_float(u[0]); out[1] = half_to_float(u[1]); break;
    case D3DDECLTYPE_FLOAT16_4:
        memcpy(u, p, 8); for (int i = 0; i < 4; i++) out[i] = half_to_float(u[i]); break;
    default: break;
    }
}

static void fetch_one(const struct d3d9emu_draw *draw, int elem, uint32_t first, uint32_t n,
                      float (*out)[4])
{
    const D3DVERTEXELEMENT9 *e = &draw->decl->elements[elem];
    const struct d3d9emu_stream *s = &draw->streams[e->Stream];
    const uint8_t *base = s->data + e->Offset + (size_t)first * s->stride;
    uint32_t type = e->Type;
    /* the common types without the switch */
    if (type == D3DDECLTYPE_FLOAT3) {
        for (uint32_t i = 0; i < n; i++) {
            memcpy(out[i], base + (size_t)i * s->stride, 12);
            out[i][3] = 1.0f;
        }
        return;
    }
    if (type == D3DDECLTYPE_FLOAT4) {
        for (uint32_t i = 0; i < n; i++) memcpy(out[i], base + (size_t)i * s->stride, 16);
        return;
    }
    if (type == D3DDECLTYPE_D3DCOLOR) {
        for (uint32_t i = 0; i < n; i++) {
            const uint8_t *p = base + (size_t)i * s->stride;
            out[i][0] = p[2] / 255.0f; out[i][1] = p[1] / 255.0f;
            out[i][2] = p[0] / 255.0f; out[i][3] = p[3] / 255.0f;
        }
        return;
    }
    for (uint32_t i = 0; i < n; i++) decode(type, base + (size_t)i * s->stride, out[i]);
}

/* Inputs of local vertices [k0, k1) of the run starting at vertex number first: those the
 * fixed-function vertex stage reads, or a vertex shader's; and the elements the draw's
 * linkage fetches (a vertex shader's inputs, or the texture coordinates and other elements a
 * pixel shader reads). An element the declaration lacks reads (0, 0, 0, 0) (Wine visual.c
 * test_vshader_input: newer Windows drivers give 0). */
void fetch_inputs(const struct draw_state *d, struct scratch *vs, const struct d3d9emu_draw *draw, uint32_t first,
                  uint32_t k0, uint32_t k1)
{
    const struct d3d9emu_vdecl *decl = draw->decl;
    struct fetched *in = &vs->in;
    const uint32_t v0 = first + k0, n = k1 - k0;
    if (d->link_on) {
        for (uint32_t j = 0; j < d->link.nfetch; j++) {
            float (*out)[4] = ext_array(vs, j) + k0;
            if (d->link.fetch[j] >= 0) fetch_one(draw, d->link.fetch[j], v0, n, out);
            else memset(out, 0, (size_t)n * sizeof(*out));
        }
        if (d->vs_on) return;
    }
    fetch_one(draw, decl->position, v0, n, in->pos + k0);
    if (decl->normal >= 0) fetch_one(draw, decl->normal, v0, n, in->normal + k0);
    if (decl->color[0] >= 0) fetch_one(draw, decl->color[0], v0, n, in->color0 + k0);
    if (decl->color[1] >= 0) fetch_one(draw, decl->color[1], v0, n, in->color1 + k0);
    if (decl->psize >= 0) {
        float tmp[4];
        const D3DVERTEXELEMENT9 *e = &decl->elements[decl->psize];
        const struct d3d9emu_stream *s = &draw->streams[e->Stream];
        const uint8_t *base = s->data + e->Offset + (size_t)v0 * s->stride;
        for (uint32_t i = 0; i < n; i++) {
            decode(e->Type, base + (size_t)i * s->stride, tmp);
            in->psize[k0 + i] = tmp[0];
        }
    }
}

/* Bytes of one element of a D3DDECLTYPE (docs/behaviour.md §6.2); 0 for UNUSED or unknown. */
uint32_t d3d9emu_decltype_size(uint32_t type)
{
    static const uint8_t sizes[] = {4, 8, 12, 16, 4, 4, 4, 8, 4, 4, 8, 4, 8, 4, 4, 4, 8};
    _Static_assert(ARRAY_LEN(sizes) == D3DDECLTYPE_FLOAT16_4 + 1, "one size per D3DDECLTYPE");
    return type < sizeof(sizes) ? sizes[type] : 0;
}
