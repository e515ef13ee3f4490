/* shade.c - one hit -> colour: the normal methods and the cut-face normal,
 * the diffuse headlight of the base frame, the background and its gradient,
 * fog, and the one 8-bit quantiser (render_internal.h).  The lights,
 * shadows and AO of richer scenes are effects.c.                            */
#include "render_internal.h"

#include <string.h>

/* The cell that holds index-space point p (clamped to the domain) and p's
 * local coordinates in it. */
static void locate(const isocast_index *x, const double p[3], uint32_t cell[3], double l[3])
{
    int a;
    for (a = 0; a < 3; a++) {
        double q = p[a], f;
        if (q < 0.0) q = 0.0;
        if (q > (double)x->cells[a]) q = (double)x->cells[a];
        f = isocast__floor_clamp(q, (double)x->cells[a] - 1.0);
        cell[a] = (uint32_t)f;
        l[a] = q - f;
    }
}

/* The corners of the cells a difference stencil reads, each loaded once: the
 * hit cell and, per axis, the neighbour the +-h point falls in.  Up to 4
 * loads instead of 6 for the central stencil; the values are the same
 * doubles, so the normals are bit for bit those of 6 separate evaluations. */
typedef struct stencil_cells {
    uint32_t cell[4][3];
    double   c[4][8];
    int      n;
} stencil_cells;

static const double *stencil_corners(const isocast_index *x, stencil_cells *sc, const uint32_t cell[3])
{
    int i;
    for (i = 0; i < sc->n; i++)
        if (sc->cell[i][0] == cell[0] && sc->cell[i][1] == cell[1] && sc->cell[i][2] == cell[2]) return sc->c[i];
    if (sc->n == 4) i = 3;        /* cannot happen for a one-axis stencil; stay correct anyway */
    else sc->n++;
    memcpy(sc->cell[i], cell, sizeof sc->cell[i]);
    isocast__load_cell(x->samples, cell[0], cell[1], cell[2], sc->c[i]);
    return sc->c[i];
}

/* The interpolant at an index-space point, clamped to the domain; 0 if it is
 * not finite. */
static int value_at(const isocast_index *x, stencil_cells *sc, const double p[3], double *out)
{
    double l[3];
    uint32_t cell[3];
    locate(x, p, cell, l);
    *out = isocast__trilerp(stencil_corners(x, sc, cell), l[0], l[1], l[2]);
    return isfinite(*out);
}

/* Finite differences of the interpolant with step h; forward if fwd. */
static int differences(const isocast_index *x, const double p[3], double h, int fwd, double grad[3])
{
    stencil_cells sc;
    double f0 = 0.0;
    int a;
    sc.n = 0;
    if (fwd && !value_at(x, &sc, p, &f0)) return 0;
    for (a = 0; a < 3; a++) {
        double q[3] = {p[0], p[1], p[2]}, fp, fm;
        q[a] = p[a] + h;
        if (!value_at(x, &sc, q, &fp)) return 0;
        if (fwd) { grad[a] = (fp - f0) / h; continue; }
        q[a] = p[a] - h;
        if (!value_at(x, &sc, q, &fm)) return 0;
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

void isocast__shading_init(isocast__shading *sh, const isocast__settings *s, int gradient, int fog)
{
    int a;
    memset(sh, 0, sizeof *sh);
    sh->normal_method = s->normal_method;
    sh->ambient = s->ambient;
    for (a = 0; a < 3; a++) {
        sh->surface[a] = s->surface[a];
        sh->background[a] = s->background[a];
        sh->bg_bottom[a] = s->bg_bottom[a];
        sh->fog_color[a] = s->fog_color[a];
        sh->background8[a] = isocast__to8(s->background[a]);
    }
    sh->background8[3] = 0;
    sh->gradient = gradient;
    sh->fog = fog;
    sh->fog_start = s->fog_start;
    sh->fog_end = s->fog_end;
    sh->height = (uint32_t)s->height;
}

void isocast__surface_normal(const isocast_index *x, const isocast__shading *sh, const isocast__effects *fx,
                             const isocast__hit *hit, const double dir[3], float n[3])
{
    double c[3], len, dd;
    int a;
    if (hit->cap < 0) {
        isocast__hit_normal(x, sh->normal_method, hit, dir, n);
        return;
    }
    /* a cut face: the clip plane's normal, or the clip box face's axis */
    if (hit->cap < ISOCAST__MAX_CLIP) for (a = 0; a < 3; a++) c[a] = fx->clip[hit->cap][a];
    else for (a = 0; a < 3; a++) c[a] = a == hit->cap - ISOCAST__MAX_CLIP ? 1.0 : 0.0;
    len = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    dd = c[0] * dir[0] + c[1] * dir[1] + c[2] * dir[2];
    for (a = 0; a < 3; a++) n[a] = (float)((dd > 0.0 ? -c[a] : c[a]) / (len > 0.0 ? len : 1.0));
}

void isocast__shade_diffuse(const isocast__shading *sh, const float n[3], const double dir[3], uint8_t rgba[4])
{
    double lambert = -(n[0] * dir[0] + n[1] * dir[1] + n[2] * dir[2]);
    double k;
    int i;
    if (lambert < 0.0) lambert = 0.0;
    k = sh->ambient + (1.0 - sh->ambient) * lambert;
    for (i = 0; i < 3; i++) rgba[i] = isocast__to8(sh->surface[i] * k);
    rgba[3] = 255;
}

/* The background colour of row py (a vertical gradient when asked). */
static void background_rgb(const isocast__shading *sh, uint32_t py, double bg[3])
{
    double w = sh->height > 1 ? (double)py / (double)(sh->height - 1) : 0.0;
    int a;
    for (a = 0; a < 3; a++)
        bg[a] = sh->gradient ? (1.0 - w) * sh->background[a] + w * sh->bg_bottom[a] : sh->background[a];
}

void isocast__shade_background(const isocast__shading *sh, uint32_t py, uint8_t rgba[4])
{
    double bg[3];
    int a;
    if (!sh->gradient) {
        memcpy(rgba, sh->background8, 4);
        return;
    }
    background_rgb(sh, py, bg);
    for (a = 0; a < 3; a++) rgba[a] = isocast__to8(bg[a]);
    rgba[3] = 255;                                /* a gradient is an opaque backdrop */
}

void isocast__shade_finish(const isocast__shading *sh, const double acc[3], double acc_a, double t, uint32_t py,
                           uint8_t rgba[4])
{
    double bg[3], fog = 0.0;
    int a;
    if (sh->fog) {
        fog = (t - sh->fog_start) / (sh->fog_end - sh->fog_start);
        fog = fog < 0.0 ? 0.0 : (fog > 1.0 ? 1.0 : fog);
    }
    background_rgb(sh, py, bg);
    for (a = 0; a < 3; a++) {
        double c = (1.0 - fog) * acc[a] + fog * acc_a * sh->fog_color[a];
        rgba[a] = isocast__to8(c + (1.0 - acc_a) * bg[a]);
    }
    rgba[3] = sh->gradient ? 255 : isocast__to8(acc_a);
}
