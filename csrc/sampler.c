/* The texture sampler (docs/behaviour.md §13.3): addressing on integer texel indices, point
 * and bilinear taps, the level of detail from the derivatives, the mip filter and anisotropic
 * taps - the same definitions as the reference device's d3d9emu/ref/sampler.py. Coordinates
 * and weights are computed in double: texel positions of huge coordinates (1e5 x a level's
 * width) keep their fractions, which float32 would not. The descriptor is validated in
 * Python (d3d9emu/hal_sampler.py); sampler_ok repeats the checks a bug would turn into an
 * out-of-bounds read. */
#include <math.h>
#include <stddef.h>

#include "d3d9types.h"
#include "sampler.h"

static int sampler_ok(const struct d3d9emu_sampler_desc *s)
{
    if (s->level_count < 1 || s->level_count > D3D9EMU_SAMPLER_MAX_LEVELS || s->base_level >= s->level_count)
        return 0;
    for (uint32_t k = 0; k < s->level_count; k++)
        if (!s->levels[k] || s->width[k] < 1 || s->height[k] < 1)
            return 0;
    return 1;
}

/* integer texel index i (a double holding an integer) -> index in [0, n); *inside = 0 for a
 * BORDER texel outside the level */
static uint32_t address(uint32_t mode, double i, uint32_t n, int *inside)
{
    double fn = (double)n, j;
    if (!isfinite(i))
        i = 0.0;                                    /* a NaN coordinate reads texel 0 */
    switch (mode) {
    case D3DTADDRESS_MIRROR: {
        double m = fmod(i, 2.0 * fn);
        if (m < 0.0) m += 2.0 * fn;
        j = m < fn ? m : 2.0 * fn - 1.0 - m;
        break;
    }
    case D3DTADDRESS_CLAMP:
        j = i;
        break;
    case D3DTADDRESS_BORDER:
        if (i < 0.0 || i >= fn) *inside = 0;
        j = i;
        break;
    case D3DTADDRESS_MIRRORONCE:
        j = i >= 0.0 ? i : -1.0 - i;
        break;
    default: {                                      /* WRAP */
        double m = fmod(i, fn);
        if (m < 0.0) m += fn;
        j = m;
        break;
    }
    }
    if (!(j >= 0.0)) j = 0.0;
    if (j > fn - 1.0) j = fn - 1.0;
    return (uint32_t)j;
}

static void texel(const struct d3d9emu_sampler_desc *s, uint32_t level, double i, double j, double out[4])
{
    int inside = 1;
    uint32_t w = s->width[level], h = s->height[level];
    uint32_t x = address(s->address_u, i, w, &inside);
    uint32_t y = address(s->address_v, j, h, &inside);
    if (!inside) {
        for (int c = 0; c < 4; c++) out[c] = s->border[c];
        return;
    }
    const float *p = s->levels[level] + 4 * ((size_t)y * w + x);
    for (int c = 0; c < 4; c++) out[c] = p[c];
}

static void level_sample(const struct d3d9emu_sampler_desc *s, uint32_t level, double u, double v, int linear,
                         double out[4])
{
    double x = u * s->width[level], y = v * s->height[level];
    if (!linear) {
        texel(s, level, floor(x), floor(y), out);
        return;
    }
    x -= 0.5;
    y -= 0.5;
    double x0 = floor(x), y0 = floor(y), fx = x - x0, fy = y - y0;
    if (!isfinite(fx)) fx = 0.0;
    if (!isfinite(fy)) fy = 0.0;
    double t00[4], t10[4], t01[4], t11[4];
    texel(s, level, x0, y0, t00);
    texel(s, level, x0 + 1.0, y0, t10);
    texel(s, level, x0, y0 + 1.0, t01);
    texel(s, level, x0 + 1.0, y0 + 1.0, t11);
    for (int c = 0; c < 4; c++)
        out[c] = (t00[c] * (1.0 - fx) + t10[c] * fx) * (1.0 - fy) + (t01[c] * (1.0 - fx) + t11[c] * fx) * fy;
}

static void mip_sample(const struct d3d9emu_sampler_desc *s, double lam, double u, double v, int linear,
                       double out[4])
{
    uint32_t last = s->level_count - 1;
    if (s->mip_filter == D3DTEXF_NONE || last == 0) {
        level_sample(s, s->base_level, u, v, linear, out);
        return;
    }
    if (!isfinite(lam)) lam = 0.0;
    if (lam < (double)s->base_level) lam = (double)s->base_level;
    if (lam > (double)last) lam = (double)last;
    if (s->mip_filter == D3DTEXF_POINT) {
        uint32_t lv = (uint32_t)floor(lam + 0.5);
        level_sample(s, lv > last ? last : lv, u, v, linear, out);
        return;
    }
    uint32_t l0 = (uint32_t)floor(lam), l1 = l0 + 1 > last ? last : l0 + 1;
    double f = lam - (double)l0, a[4], b[4];
    level_sample(s, l0, u, v, linear, a);
    level_sample(s, l1, u, v, linear, b);
    for (int c = 0; c < 4; c++) out[c] = a[c] * (1.0 - f) + b[c] * f;
}

static int is_linear(uint32_t f)
{
    return f == D3DTEXF_LINEAR || f == D3DTEXF_ANISOTROPIC;
}

static void sample_one(const struct d3d9emu_sampler_desc *s, double u, double v, const float *d, const float *lod,
                       const float *bias, float out[4])
{
    double W = s->width[0], H = s->height[0], lam, taps = 1.0, du = 0.0, dv = 0.0;
    if (lod) {
        lam = (double)*lod + s->lod_bias;
    } else {
        double ax = d[0] * W, ay = d[1] * H, bx = d[2] * W, by = d[3] * H;
        double lx = hypot(ax, ay), ly = hypot(bx, by);
        double major = lx > ly ? lx : ly, minor = lx > ly ? ly : lx;
        if (s->min_filter == D3DTEXF_ANISOTROPIC && s->max_anisotropy > 1) {
            double ratio = minor > 0.0 ? major / minor : (double)s->max_anisotropy;
            taps = ceil(ratio);
            if (!(taps >= 1.0)) taps = 1.0;
            if (taps > s->max_anisotropy) taps = s->max_anisotropy;
        }
        lam = log2(major / taps) + s->lod_bias;
        du = lx >= ly ? d[0] : d[2];
        dv = lx >= ly ? d[1] : d[3];
    }
    if (bias) lam += *bias;
    if (isnan(lam)) lam = -INFINITY;                 /* no derivatives: magnification */
    double acc[4] = {0, 0, 0, 0}, t[4];
    if (lam <= 0.0) {
        level_sample(s, s->base_level, u, v, is_linear(s->mag_filter), acc);
    } else {
        int k = (int)taps;
        for (int i = 0; i < k; i++) {
            double off = ((double)i + 0.5) / (double)k - 0.5;
            mip_sample(s, lam, u + off * du, v + off * dv, is_linear(s->min_filter), t);
            for (int c = 0; c < 4; c++) acc[c] += t[c];
        }
        for (int c = 0; c < 4; c++) acc[c] /= (double)k;
    }
    for (int c = 0; c < 4; c++) out[c] = (float)acc[c];
}

int d3d9emu_sample(const struct d3d9emu_sampler_desc *desc, uint32_t n, const float *uv, const float *derivatives,
                   const float *lod, const float *bias, float *out)
{
    if (!sampler_ok(desc) || !uv || !out || (!derivatives && !lod))
        return -1;
    for (uint32_t k = 0; k < n; k++)
        sample_one(desc, uv[2 * k], uv[2 * k + 1], derivatives ? derivatives + 4 * k : NULL, lod ? lod + k : NULL,
                   bias ? bias + k : NULL, out + 4 * k);
    return 0;
}
