/* shade.c - normals at hits and the diffuse headlight. */
#include "isocast_internal.h"

/* The interpolant at an index-space point, clamped to the domain; 0 if its cell is empty. */
static int value_at(const isocast_index *x, const double p[3], double *out)
{
    double c[8], l[3];
    uint32_t cell[3];
    int a;
    for (a = 0; a < 3; a++) {
        double q = p[a], f;
        if (q < 0.0) q = 0.0;
        if (q > (double)x->cells[a]) q = (double)x->cells[a];
        f = floor(q);
        if (f > (double)x->cells[a] - 1.0) f = (double)x->cells[a] - 1.0;
        cell[a] = (uint32_t)f;
        l[a] = q - f;
    }
    isocast__load_cell(x->samples, cell[0], cell[1], cell[2], c);
    *out = isocast__trilerp(c, l[0], l[1], l[2]);
    return isfinite(*out);
}

/* Finite differences of the interpolant with step h; forward if fwd. */
static int differences(const isocast_index *x, const double p[3], double h, int fwd, double grad[3])
{
    double f0 = 0.0;
    int a;
    if (fwd && !value_at(x, p, &f0)) return 0;
    for (a = 0; a < 3; a++) {
        double q[3] = {p[0], p[1], p[2]}, fp, fm;
        q[a] = p[a] + h;
        if (!value_at(x, q, &fp)) return 0;
        if (fwd) { grad[a] = (fp - f0) / h; continue; }
        q[a] = p[a] - h;
        if (!value_at(x, q, &fm)) return 0;
        grad[a] = (fp - fm) / (2.0 * h);
    }
    return 1;
}

/* Sample (x,y,z) clamped to the volume. */
static double sample_clamped(const isocast_index *x, int64_t i, int64_t j, int64_t k)
{
    const isocast__samples *s = x->samples;
    if (i < 0) i = 0;
    if (j < 0) j = 0;
    if (k < 0) k = 0;
    if (i >= (int64_t)s->n[0]) i = (int64_t)s->n[0] - 1;
    if (j >= (int64_t)s->n[1]) j = (int64_t)s->n[1] - 1;
    if (k >= (int64_t)s->n[2]) k = (int64_t)s->n[2] - 1;
    return isocast__load(s, isocast__sample_offset(s, (uint32_t)i, (uint32_t)j, (uint32_t)k));
}

/* Central differences at the hit cell's 8 vertices (one-sided at the volume's
 * border), trilinearly interpolated at the hit. */
static int vertex_differences(const isocast_index *x, const isocast__hit *hit, double grad[3])
{
    double g[3][8];
    int v, a;
    for (v = 0; v < 8; v++) {
        int64_t p[3];
        for (a = 0; a < 3; a++) p[a] = (int64_t)hit->cell[a] + ((v >> a) & 1);
        for (a = 0; a < 3; a++) {
            int64_t lo[3] = {p[0], p[1], p[2]}, hi[3] = {p[0], p[1], p[2]};
            double h;
            lo[a] = p[a] > 0 ? p[a] - 1 : 0;
            hi[a] = p[a] + 1 < (int64_t)x->samples->n[a] ? p[a] + 1 : p[a];
            h = (double)(hi[a] - lo[a]);
            g[a][v] = h > 0.0 ? (sample_clamped(x, hi[0], hi[1], hi[2]) - sample_clamped(x, lo[0], lo[1], lo[2])) / h : 0.0;
            if (!isfinite(g[a][v])) return 0;
        }
    }
    for (a = 0; a < 3; a++) grad[a] = isocast__trilerp(g[a], hit->local[0], hit->local[1], hit->local[2]);
    return 1;
}

void isocast__hit_normal(const isocast_index *x, int method, const isocast__hit *hit,
                         const double dir[3], float n_out[3])
{
    const double *sp = x->volume->spacing;
    double p[3], g[3], len, dd;
    int a, ok = 0;
    for (a = 0; a < 3; a++) p[a] = (double)hit->cell[a] + hit->local[a];
    if (method == ISOCAST_NORMAL_CENTRAL) ok = differences(x, p, 0.5, 0, g);
    else if (method == ISOCAST_NORMAL_FORWARD) ok = differences(x, p, 1.0, 1, g);
    else if (method == ISOCAST_NORMAL_INTERP_CD) ok = vertex_differences(x, hit, g);
    if (!ok) isocast__trilinear_gradient(hit->g, hit->local[0], hit->local[1], hit->local[2], g);
    /* Index-space gradient to world space: d/dworld = d/dindex / spacing. */
    for (a = 0; a < 3; a++) g[a] /= sp[a];
    len = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (!(len > 0.0) || !isfinite(len)) {
        for (a = 0; a < 3; a++) n_out[a] = (float)-dir[a];
        return;
    }
    dd = (g[0] * dir[0] + g[1] * dir[1] + g[2] * dir[2]) / len;
    for (a = 0; a < 3; a++) n_out[a] = (float)((dd > 0.0 ? -g[a] : g[a]) / len);
}

void isocast__shade_diffuse(const isocast__shade_params *sp, const float n[3], const double dir[3],
                            uint8_t rgba[4])
{
    double lambert = -(n[0] * dir[0] + n[1] * dir[1] + n[2] * dir[2]);
    double k;
    int i;
    if (lambert < 0.0) lambert = 0.0;
    k = sp->ambient + (1.0 - sp->ambient) * lambert;
    for (i = 0; i < 3; i++) {
        double c = sp->surface[i] * k;
        c = c <= 0.0 ? 0.0 : (c >= 1.0 ? 1.0 : c);
        rgba[i] = (uint8_t)(c * 255.0 + 0.5);
    }
    rgba[3] = 255;
}
