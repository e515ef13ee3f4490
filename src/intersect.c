/* intersect.c - the first crossing of a ray with the trilinear isosurface in one cell.
 *
 * Along the segment a -> e the interpolant is a cubic g(s) on s in [0,1].
 * We never divide by its leading coefficients (they are often exactly zero:
 * axis-parallel rays, fields separable along an axis such as Marschner-Lobb).
 * Instead the roots of g' split [0,1] into monotone pieces (Marmitt et al.
 * 2004), the first piece whose ends differ in class brackets the hit, and
 * regula falsi refines it.  The end values come from the face-consistent
 * lerp form, so two cells agree bit for bit on their shared face.           */
#include "isocast_internal.h"

#include <float.h>

#define REAL double
#define FN(name) name##_d
#include "intersect_impl.h"
#undef REAL
#undef FN
#define REAL float
#define FN(name) name##_f
#include "intersect_impl.h"
#undef REAL
#undef FN

/* The accuracy levels: the one table of what each names. */
static const struct { int level, method, steps; } levels[] = {
    {ISOCAST_ACCURACY_FAST,     ISOCAST_INTERSECT_NEUBAUER, 1},
    {ISOCAST_ACCURACY_BALANCED, ISOCAST_INTERSECT_MARMITT,  2},
    {ISOCAST_ACCURACY_EXACT,    ISOCAST_INTERSECT_MARMITT,  0},
};

void isocast__solver_for_level(isocast__solver *sv, int level)
{
    size_t i, pick = 1;                                  /* unknown: balanced */
    for (i = 0; i < sizeof levels / sizeof levels[0]; i++)
        if (levels[i].level == level) pick = i;
    sv->method = levels[pick].method;
    sv->steps = levels[pick].steps;
}

int isocast__level_of_solver(int method, int steps)
{
    size_t i;
    for (i = 0; i < sizeof levels / sizeof levels[0]; i++)
        if (levels[i].method == method && levels[i].steps == steps) return levels[i].level;
    return 0;
}

/* The corners in float, or 0 when the cell must be solved in double.  The
 * isovalue is already subtracted in double.  The largest intermediate of the
 * float solve is the discriminant of g' in the extrema step: with M the
 * largest |corner| every cubic coefficient is below 24 M along a segment of
 * the unit cell, so disc < 2^13 M^2, which stays finite in float for
 * M < 2^57; the smallest terms must stay normal for M > 2^-50.  Outside
 * [2^-50, 2^56] the corners are scaled by a power of two that brings M near
 * 1 (no sign and no root changes).  A non-zero corner that would still
 * become zero or subnormal in float (a range of more than 2^100 in one cell)
 * cannot keep its class: such cells are solved in double. */
static inline int corners_to_float(const double g[8], float gf[8])
{
    double m = 0.0, least = INFINITY, scale;
    int i, ex;
    for (i = 0; i < 8; i++) {
        double v = fabs(g[i]);
        m = v > m ? v : m;
        least = v < least ? v : least;
    }
    if (m >= 0x1p-50 && m <= 0x1p56 && least >= (double)FLT_MIN) {
        for (i = 0; i < 8; i++) gf[i] = (float)g[i];     /* the common case: safe as it is */
        return 1;
    }
    /* rare: zero corners, huge or tiny values */
    scale = 1.0;
    if (m > 0.0 && !(m >= 0x1p-50 && m <= 0x1p56)) {
        (void)frexp(m, &ex);
        scale = ldexp(1.0, -ex);
    }
    for (i = 0; i < 8; i++) {
        double v = g[i] * scale;
        if (v != 0.0 && !(fabs(v) >= (double)FLT_MIN)) return 0;
        gf[i] = (float)v;
    }
    return 1;
}

int isocast__class_at(const double g[8], const double p[3], const isocast__solver *sv)
{
    float gf[8];
    if (sv->precision == ISOCAST_PRECISION_FLOAT && corners_to_float(g, gf))
        return trilerp_f(gf, (float)p[0], (float)p[1], (float)p[2]) >= 0.0f;
    return trilerp_d(g, p[0], p[1], p[2]) >= 0.0;
}

int isocast__intersect_cell(const double g[8], const double a[3], const double e[3], int ref_inside,
                            const isocast__solver *sv, isocast__cell_hit *hit)
{
    float gf[8], af[3], ef[3];
    if (sv->precision == ISOCAST_PRECISION_FLOAT && corners_to_float(g, gf)) {
        int i;
        for (i = 0; i < 3; i++) { af[i] = (float)a[i]; ef[i] = (float)e[i]; }
        return solve_f(gf, af, ef, ref_inside, sv, hit);
    }
    return solve_d(g, a, e, ref_inside, sv, hit);
}

void isocast__refine_hit(isocast__hit *hit)
{
    isocast__solver sv;
    isocast__cell_hit ch;
    int i;
    if (hit->cap >= 0 || !(hit->tb > hit->ta)) return;
    isocast__solver_for_level(&sv, ISOCAST_ACCURACY_EXACT);
    sv.precision = ISOCAST_PRECISION_DOUBLE;
    if (!isocast__intersect_cell(hit->g, hit->a, hit->e, hit->ref, &sv, &ch)) return;
    hit->t = hit->ta + ch.s * (hit->tb - hit->ta);
    hit->err = ch.bracket * (hit->tb - hit->ta) + 1e-12 * (fabs(hit->t) + 1.0);
    for (i = 0; i < 3; i++) hit->local[i] = hit->a[i] + ch.s * (hit->e[i] - hit->a[i]);
}

void isocast__trilinear_gradient(const double c[8], double u, double v, double w, double grad[3])
{
    double y0, y1, z0, z1;
    /* d/du: differences along x, lerped in y then z. */
    y0 = (1.0 - v) * (c[1] - c[0]) + v * (c[3] - c[2]);
    y1 = (1.0 - v) * (c[5] - c[4]) + v * (c[7] - c[6]);
    grad[0] = (1.0 - w) * y0 + w * y1;
    z0 = (1.0 - u) * (c[2] - c[0]) + u * (c[3] - c[1]);
    z1 = (1.0 - u) * (c[6] - c[4]) + u * (c[7] - c[5]);
    grad[1] = (1.0 - w) * z0 + w * z1;
    y0 = (1.0 - u) * c[0] + u * c[1];
    y1 = (1.0 - u) * c[2] + u * c[3];
    z0 = (1.0 - u) * c[4] + u * c[5];
    z1 = (1.0 - u) * c[6] + u * c[7];
    grad[2] = ((1.0 - v) * z0 + v * z1) - ((1.0 - v) * y0 + v * y1);
}
