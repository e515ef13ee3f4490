/* effects.c - the shading a scene asks for beyond the base diffuse headlight:
 * several lights, Blinn-Phong specular, hard shadows and ambient occlusion
 * through the same index.  Only frames whose plan includes one of these run
 * this code (see renderer.c); the base frame keeps its own short path.       */
#include "isocast_internal.h"

#include <string.h>

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static int normalize3(double v[3])
{
    double n = sqrt(dot3(v, v));
    if (!(n > 0.0) || !isfinite(n)) return 0;
    v[0] /= n; v[1] /= n; v[2] /= n;
    return 1;
}

void isocast__secondary_origin(const isocast_index *x, const isocast__hit *hit, const double p[3],
                               const float n[3], const double toward[3], double org[3], double *tmin)
{
    /* The true crossing lies within hit->err of p along the primary ray, so it
     * is at most err from p in any direction: stepping 2 err (plus rounding
     * room relative to the coordinates, and 1e-6 voxel for the float solve,
     * whose local coordinates resolve about 1e-7 of a cell) off the surface,
     * on the side the secondary ray leaves into, clears it without skipping
     * real occluders. */
    const double *sp = x->volume->spacing;
    double side = (double)n[0] * toward[0] + (double)n[1] * toward[1] + (double)n[2] * toward[2];
    double scale = sp[0] > sp[1] ? sp[0] : sp[1], off;
    int a;
    if (sp[2] > scale) scale = sp[2];
    off = 2.0 * hit->err * scale + 1e-9 * (fabs(p[0]) + fabs(p[1]) + fabs(p[2])) + 1e-6 * scale;
    for (a = 0; a < 3; a++) org[a] = p[a] + (side >= 0.0 ? off : -off) * (double)n[a];
    *tmin = 0.0;
}

int isocast__occluded(const isocast__trace_ctx *ctx, const double org[3], const double dir[3], double tmin,
                      double tmax)
{
    isocast__ray ray;
    isocast__hit hit;
    if (!isocast__ray_setup(ctx, org, dir, tmin, tmax, &ray)) return 0;
    /* Any hit is a blocker: the first crossing found ends the query. */
    return isocast__trace_standard(ctx, &ray, &hit);
}

/* A hash of the pixel and seed: the per-pixel rotation of the AO pattern. */
static uint32_t hash3(uint32_t a, uint32_t b, uint32_t c)
{
    uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u ^ (c + 0x165667B1u) * 0xC2B2AE3Du;
    h ^= h >> 15; h *= 0x2C1B3C6Du; h ^= h >> 12; h *= 0x297A2D39u; h ^= h >> 15;
    return h;
}

static double radical_inverse(uint32_t i)
{
    i = (i << 16) | (i >> 16);
    i = ((i & 0x55555555u) << 1) | ((i & 0xAAAAAAAAu) >> 1);
    i = ((i & 0x33333333u) << 2) | ((i & 0xCCCCCCCCu) >> 2);
    i = ((i & 0x0F0F0F0Fu) << 4) | ((i & 0xF0F0F0F0u) >> 4);
    i = ((i & 0x00FF00FFu) << 8) | ((i & 0xFF00FF00u) >> 8);
    return (double)i * (1.0 / 4294967296.0);
}

/* Fraction of n cosine-weighted hemisphere rays of length radius that escape:
 * a Hammersley set, rotated per pixel (Cranley-Patterson) from a seeded hash,
 * so every image is reproducible. */
static double ambient_visibility(const isocast__effects *fx, const isocast__trace_ctx *ctx, const isocast__hit *hit,
                                 const double p[3], const float n[3], uint32_t px, uint32_t py)
{
    double nn[3] = {n[0], n[1], n[2]}, t1[3], t2[3], org[3], tmin;
    uint32_t h = hash3(px, py, fx->ao_seed);
    double u0 = (double)(h & 0xffffu) / 65536.0, v0 = (double)(h >> 16) / 65536.0;
    int i, open = 0;
    /* an orthonormal frame around the normal */
    if (fabs(nn[0]) < 0.6) { t1[0] = 0.0; t1[1] = -nn[2]; t1[2] = nn[1]; }
    else { t1[0] = -nn[2]; t1[1] = 0.0; t1[2] = nn[0]; }
    normalize3(t1);
    t2[0] = nn[1] * t1[2] - nn[2] * t1[1];
    t2[1] = nn[2] * t1[0] - nn[0] * t1[2];
    t2[2] = nn[0] * t1[1] - nn[1] * t1[0];
    isocast__secondary_origin(ctx->index, hit, p, n, nn, org, &tmin);
    for (i = 0; i < fx->ao_samples; i++) {
        double u = ((double)i + 0.5) / fx->ao_samples + u0, v = radical_inverse((uint32_t)i) + v0, r, phi, d[3];
        int a;
        if (u >= 1.0) u -= 1.0;
        if (v >= 1.0) v -= 1.0;
        r = sqrt(u);
        phi = 2.0 * 3.14159265358979323846 * v;
        for (a = 0; a < 3; a++)
            d[a] = r * cos(phi) * t1[a] + r * sin(phi) * t2[a] + sqrt(1.0 - u) * nn[a];
        normalize3(d);
        open += !isocast__occluded(ctx, org, d, tmin, fx->ao_radius);
    }
    return (double)open / (double)fx->ao_samples;
}

void isocast__shade_effects(const isocast__effects *fx, const isocast__trace_ctx *ctx, const isocast__hit *hit,
                            const double org[3], const double dir[3], uint32_t px, uint32_t py,
                            const float n[3], double rgb[3])
{
    const isocast__surface *sf = &fx->surf[hit->surface >= 0 && hit->surface < fx->nsurf ? hit->surface : 0];
    double p[3], nn[3] = {n[0], n[1], n[2]}, vis_ao = 1.0, ps[3];
    isocast__hit sharp = *hit;
    int a, l, secondary = fx->ao_samples > 0;
    for (l = 0; l < fx->nlights; l++) secondary |= fx->lights[l].shadows;
    /* Secondary rays leave from the exact crossing: a coarse level's wide
     * bracket would push their origins past thin surfaces (light leaks). */
    if (secondary) isocast__refine_hit(&sharp);
    for (a = 0; a < 3; a++) {
        p[a] = org[a] + hit->t * dir[a];
        ps[a] = org[a] + sharp.t * dir[a];
        rgb[a] = fx->ambient * sf->color[a];
    }
    for (l = 0; l < fx->nlights; l++) {
        const isocast__light *lt = &fx->lights[l];
        double L[3], dist = INFINITY, ndl, spec = 0.0;
        if (lt->type == ISOCAST_LIGHT_HEADLIGHT) { for (a = 0; a < 3; a++) L[a] = -dir[a]; }
        else if (lt->type == ISOCAST_LIGHT_DIRECTIONAL) { for (a = 0; a < 3; a++) L[a] = -lt->vec[a]; }
        else {
            for (a = 0; a < 3; a++) L[a] = lt->vec[a] - p[a];
            dist = sqrt(dot3(L, L));
            if (!normalize3(L)) continue;
        }
        ndl = dot3(nn, L);
        if (ndl <= 0.0) continue;                 /* the light is behind the visible side */
        if (lt->shadows) {
            double so[3], tmin;
            isocast__secondary_origin(ctx->index, &sharp, ps, n, L, so, &tmin);
            if (isocast__occluded(ctx, so, L, tmin, dist)) continue;
        }
        if (fx->specular > 0.0) {
            double hv[3];
            for (a = 0; a < 3; a++) hv[a] = L[a] - dir[a];
            if (normalize3(hv)) {
                double c = dot3(nn, hv);
                spec = c > 0.0 ? fx->specular * pow(c, fx->shininess) : 0.0;
            }
        }
        for (a = 0; a < 3; a++) rgb[a] += lt->color[a] * (ndl * (1.0 - fx->ambient) * sf->color[a] + spec);
    }
    if (fx->ao_samples > 0) vis_ao = ambient_visibility(fx, ctx, &sharp, ps, n, px, py);
    for (a = 0; a < 3; a++) rgb[a] *= vis_ao;
}
