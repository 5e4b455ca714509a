/* light.c - fixed-function per-vertex lighting in camera space (spec digest §3).
 *
 * Consumes: fetched positions, normals and vertex colours, the material, the compact list of
 * enabled lights and the lighting render states. Produces: diffuse rgba (and specular rgba
 * when SPECULARENABLE) per vertex, clamped to [0, 1]. The per-light work is prepared once per
 * draw (light position and direction in camera space, spot cosines), so the per-vertex loop
 * does no matrix work for lights; terms that are off (specular, attenuation of directional
 * lights, the spot factor of point lights) are not computed.
 */
#include <float.h>
#include "internal.h"

struct prepared_light {
    int type;
    float diffuse[4], specular[4], ambient[4];
    float pos[3];      /* camera space (point, spot) */
    float dir[3];      /* camera space, unit (directional: toward the light; spot: spot axis) */
    float range, falloff, att0, att1, att2;
    float cos_theta, cos_phi;   /* of the half angles */
};

static void color_from(float out[4], const D3DCOLORVALUE *c)
{
    out[0] = c->r; out[1] = c->g; out[2] = c->b; out[3] = c->a;
}

static void normalize3(float v[3])
{
    float l = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0.0f) { v[0] /= l; v[1] /= l; v[2] /= l; }
}

static int prepare_lights(const struct context *ctx, struct prepared_light *out)
{
    const struct d3d9emu_state *s = &ctx->state;
    const D3DMATRIX *v = &s->view;
    int n = 0;
    for (uint32_t i = 0; i < s->num_lights && i < D3D9EMU_MAX_LIGHTS; i++) {
        const D3DLIGHT9 *l = &s->lights[i];
        struct prepared_light *p = &out[n];
        if (l->Type != D3DLIGHT_POINT && l->Type != D3DLIGHT_SPOT && l->Type != D3DLIGHT_DIRECTIONAL)
            continue;   /* DXVK ignores lights of an invalid type (spec digest §3.7) */
        p->type = (int)l->Type;
        color_from(p->diffuse, &l->Diffuse);
        color_from(p->specular, &l->Specular);
        color_from(p->ambient, &l->Ambient);
        const float *P = &l->Position.x, *D = &l->Direction.x;
        for (int j = 0; j < 3; j++) {
            p->pos[j] = P[0] * v->m[0][j] + P[1] * v->m[1][j] + P[2] * v->m[2][j] + v->m[3][j];
            p->dir[j] = D[0] * v->m[0][j] + D[1] * v->m[1][j] + D[2] * v->m[2][j];
        }
        normalize3(p->dir);
        if (p->type == D3DLIGHT_DIRECTIONAL) {
            for (int j = 0; j < 3; j++) p->dir[j] = -p->dir[j];   /* L = -Direction */
        }
        p->range = l->Range;
        p->falloff = l->Falloff;
        p->att0 = l->Attenuation0;
        p->att1 = l->Attenuation1;
        p->att2 = l->Attenuation2;
        p->cos_theta = cosf(l->Theta * 0.5f);
        p->cos_phi = cosf(l->Phi * 0.5f);
        n++;
    }
    return n;
}

/* Where each material colour comes from for this draw: the material, or a vertex colour
 * (only with COLORVERTEX on and that colour present in the declaration, §3.5). */
static const float *pick_source(const struct context *ctx, const struct d3d9emu_vdecl *decl,
                                int state, const float *material, const float (*c0)[4],
                                const float (*c1)[4], size_t *stride)
{
    const uint32_t *rs = ctx->state.rs;
    uint32_t src = rs[state];
    *stride = 0;
    if (rs[D3DRS_COLORVERTEX]) {
        if (src == D3DMCS_COLOR1 && decl->color[0] >= 0) { *stride = 4; return c0[0]; }
        if (src == D3DMCS_COLOR2 && decl->color[1] >= 0) { *stride = 4; return c1[0]; }
    }
    return material;
}

void light_vertices(struct context *ctx, const struct d3d9emu_vdecl *decl, uint32_t n,
                    float *vary, int nv)
{
    const struct d3d9emu_state *s = &ctx->state;
    const struct derived *d = &ctx->d;
    const struct fetched *in = &ctx->in;
    const uint32_t *rs = s->rs;
    struct prepared_light lights[D3D9EMU_MAX_LIGHTS];
    const int nl = prepare_lights(ctx, lights);
    const int has_normal = decl->normal >= 0;
    const int normalize = rs[D3DRS_NORMALIZENORMALS] != 0;
    const int specular = d->fs.specular;
    const int local_viewer = rs[D3DRS_LOCALVIEWER] != 0;
    const float power = s->material.Power;
    float mat_d[4], mat_a[4], mat_s[4], mat_e[4], ga[4];
    color_from(mat_d, &s->material.Diffuse);
    color_from(mat_a, &s->material.Ambient);
    color_from(mat_s, &s->material.Specular);
    color_from(mat_e, &s->material.Emissive);
    uint32_t amb = rs[D3DRS_AMBIENT];
    ga[0] = ((amb >> 16) & 0xff) / 255.0f;
    ga[1] = ((amb >> 8) & 0xff) / 255.0f;
    ga[2] = (amb & 0xff) / 255.0f;
    ga[3] = ((amb >> 24) & 0xff) / 255.0f;

    size_t sd, sa, ss, se;
    const float *src_d = pick_source(ctx, decl, D3DRS_DIFFUSEMATERIALSOURCE, mat_d, in->color0, in->color1, &sd);
    const float *src_a = pick_source(ctx, decl, D3DRS_AMBIENTMATERIALSOURCE, mat_a, in->color0, in->color1, &sa);
    const float *src_s = pick_source(ctx, decl, D3DRS_SPECULARMATERIALSOURCE, mat_s, in->color0, in->color1, &ss);
    const float *src_e = pick_source(ctx, decl, D3DRS_EMISSIVEMATERIALSOURCE, mat_e, in->color0, in->color1, &se);
    const float (*wv)[4] = d->wv;
    const float (*nm)[3] = d->normal_matrix;

    for (uint32_t i = 0; i < n; i++) {
        const float *q = in->pos[i];
        float V[3], N[3] = {0.0f, 0.0f, 0.0f};
        for (int j = 0; j < 3; j++)
            V[j] = q[0] * wv[0][j] + q[1] * wv[1][j] + q[2] * wv[2][j] + q[3] * wv[3][j];
        if (has_normal) {
            const float *m = in->normal[i];
            for (int j = 0; j < 3; j++) N[j] = m[0] * nm[0][j] + m[1] * nm[1][j] + m[2] * nm[2][j];
            if (normalize) normalize3(N);
        }
        const float *cd = src_d + i * sd, *ca = src_a + i * sa;
        const float *cs = src_s + i * ss, *ce = src_e + i * se;
        float acc_a[3] = {0, 0, 0}, acc_d[3] = {0, 0, 0}, acc_s[4] = {0, 0, 0, 0};
        float eye[3] = {0.0f, 0.0f, -1.0f};   /* non-local viewer, spec digest §10 row 1 */
        if (specular && local_viewer) {
            eye[0] = -V[0]; eye[1] = -V[1]; eye[2] = -V[2];
            normalize3(eye);
        }
        for (int k = 0; k < nl; k++) {
            const struct prepared_light *l = &lights[k];
            float L[3], A = 1.0f;
            if (l->type == D3DLIGHT_DIRECTIONAL) {
                L[0] = l->dir[0]; L[1] = l->dir[1]; L[2] = l->dir[2];
            } else {
                L[0] = l->pos[0] - V[0]; L[1] = l->pos[1] - V[1]; L[2] = l->pos[2] - V[2];
                float dist = sqrtf(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
                if (dist > l->range) continue;          /* lit when d == Range (§3.2) */
                if (dist > 0.0f) { L[0] /= dist; L[1] /= dist; L[2] /= dist; }
                A = 1.0f / (l->att0 + l->att1 * dist + l->att2 * dist * dist);
                if (!(A <= FLT_MAX)) A = FLT_MAX;      /* all-zero attenuation: DXVK clamps */
                if (l->type == D3DLIGHT_SPOT) {
                    float rho = -(L[0] * l->dir[0] + L[1] * l->dir[1] + L[2] * l->dir[2]);
                    if (rho <= l->cos_phi && !(rho > l->cos_theta)) continue;
                    if (!(rho > l->cos_theta))
                        A *= powf((rho - l->cos_phi) / (l->cos_theta - l->cos_phi), l->falloff);
                }
            }
            for (int j = 0; j < 3; j++) acc_a[j] += l->ambient[j] * A;
            if (!has_normal) continue;
            float ndl = sat(N[0] * L[0] + N[1] * L[1] + N[2] * L[2]);
            if (!(ndl > 0.0f)) continue;
            for (int j = 0; j < 3; j++) acc_d[j] += l->diffuse[j] * (ndl * A);
            if (!specular) continue;
            float H[3] = {L[0] + eye[0], L[1] + eye[1], L[2] + eye[2]};
            normalize3(H);
            float ndh = sat(N[0] * H[0] + N[1] * H[1] + N[2] * H[2]);
            if (!(ndh > 0.0f)) continue;
            float f = powf(ndh, power) * A;
            for (int j = 0; j < 4; j++) acc_s[j] += l->specular[j] * f;
        }
        float *o = vary + (size_t)i * nv;
        for (int j = 0; j < 3; j++) o[j] = sat(ce[j] + ca[j] * (ga[j] + acc_a[j]) + cd[j] * acc_d[j]);
        o[3] = sat(cd[3]);
        if (nv > 4)
            for (int j = 0; j < 4; j++) o[4 + j] = sat(cs[j] * acc_s[j]);
    }
}
