/* The texture sampler of the C device: one plain function over a sampler descriptor and
 * coordinates (csrc/sampler.c), by the definitions of docs/behaviour.md §13.3. Python builds
 * and validates every descriptor (d3d9emu/hal_sampler.py): the level pointers, their sizes
 * and the enumerated states; the sampler only checks the cheap bounds itself. This header is
 * also part of the cffi cdef. */
#ifndef D3D9EMU_SAMPLER_H
#define D3D9EMU_SAMPLER_H

#include <stdint.h>

#define D3D9EMU_SAMPLER_MAX_LEVELS 16

/* A texture as the sampler sees it, with the sampler's states: levels of float32 RGBA
 * (row-major, width * height * 4 floats each, already decoded from the texture's format and,
 * with SRGBTEXTURE, converted to linear). */
struct d3d9emu_sampler_desc {
    const float *levels[16];
    uint32_t width[16];
    uint32_t height[16];
    uint32_t level_count;          /* 1 .. 16 */
    uint32_t base_level;           /* max(MAXMIPLEVEL, LOD), or LOD with MIPFILTER NONE; < level_count */
    uint32_t address_u, address_v; /* D3DTADDRESS_* */
    uint32_t mag_filter, min_filter, mip_filter;   /* D3DTEXF_* */
    uint32_t max_anisotropy;       /* 1 .. 16 */
    float lod_bias;                /* MIPMAPLODBIAS */
    float border[4];               /* BORDERCOLOR as r, g, b, a */
};

/* Sample n points: uv (n x 2), derivatives (n x 4: du/dx, dv/dx, du/dy, dv/dy, normalised
 * coordinates) or NULL with lod (n levels of detail, texldl) ; bias (n, texldb) may be NULL.
 * out: n x 4 RGBA. Returns 0, or -1 for a descriptor that fails the sampler's own checks. */
int d3d9emu_sample(const struct d3d9emu_sampler_desc *desc, uint32_t n, const float *uv, const float *derivatives,
                   const float *lod, const float *bias, float *out);

#endif
