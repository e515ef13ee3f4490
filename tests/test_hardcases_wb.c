/* test_hardcases_wb.c - the hard cases H1..H14 of ../shared/ACCURACY.md section 4
 * and its "further cases", at every accuracy level (fast, balanced, exact) and
 * both solve precisions (float, double).
 *
 * White box: single rays are traced with isocast__ray_setup/isocast__trace_standard
 * (the renderer's code path), and compared with closed forms or with an
 * independent long-double reference tracer written here (sorted slab
 * crossings, the cubic along each cell, splits at the roots of its derivative,
 * bisection on the closed-solid class g >= 0; see ACCURACY.md section 5).
 *
 * What is asserted per level (ACCURACY.md sections 2 and 6):
 *   exact     |dt| <= 1e-9 voxel (double) / 1e-5 (float), except where the
 *             root itself is ill-conditioned (near-tangent): there the bound is
 *             the attainable accuracy, cond * eps, at most ~sqrt(eps) (tangent).
 *   balanced  the study's worst case, |dt| <= 0.12 voxel, no miss, no false hit;
 *             on fields that are linear along the ray the exact bound.
 *   fast      (Neubauer, one step) the exact bound where the field is linear
 *             along the ray; elsewhere its documented behaviour: it never
 *             reports a false hit; where the reference's cell changes class
 *             between its entry and exit the hit lies in that cell (a one-step
 *             estimate, O(h^2 curvature)); where it does not (two crossings in
 *             one cell) the ray misses or hits something further on.  H3 and H4
 *             (no sign change at all) assert that it finds nothing.
 * further_scale_invariance sweeps every power of ten from 1e-30 to 1e30
 * (the float solve scales the corners by a power of two; see there), and
 * further_non_level_methods checks LINEAR, NEUBAUER and MARMITT at step
 * counts no accuracy level uses, through the public API.
 * Every frame sets its render mode, accuracy (or method and steps) and
 * precision and reads them back.
 * Every hit's t and normal (all four normal methods) must be finite.
 */
#include "testutil.h"
#include "render_internal.h"

#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NLEVELS 3
#define NPREC   2
static const int levels[NLEVELS] = {ISOCAST_ACCURACY_FAST, ISOCAST_ACCURACY_BALANCED, ISOCAST_ACCURACY_EXACT};
static const int precs[NPREC] = {ISOCAST_PRECISION_FLOAT, ISOCAST_PRECISION_DOUBLE};
static const char *level_name(int lv)
{
    return lv == ISOCAST_ACCURACY_FAST ? "fast" : lv == ISOCAST_ACCURACY_BALANCED ? "balanced" : "exact";
}
static const char *prec_name(int p) { return p == ISOCAST_PRECISION_FLOAT ? "float" : "double"; }

#define EPS_F 5.9604644775390625e-08   /* unit roundoff of float  */
#define EPS_D 1.1102230246251565e-16   /* unit roundoff of double */
#define BALANCED_WORST 0.12            /* ACCURACY.md: Marmitt + 2 steps, worst case */
#define DIAG_C 0.57735026918962584     /* 1/sqrt(3) as a double: DIAG's three identical components */

/* ---------------------------------------------------------------- volumes --- */

static isocast_volume *vol_make(uint32_t nx, uint32_t ny, uint32_t nz, isocast_scalar_type type,
                                const void *data, const double spacing[3])
{
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *v = NULL;
    d.dims[0] = nx; d.dims[1] = ny; d.dims[2] = nz;
    d.type = type;
    d.data = data;
    d.data_size = (size_t)nx * ny * nz * isocast_scalar_size(type);
    if (spacing) {
        d.spacing.x = (float)spacing[0];
        d.spacing.y = (float)spacing[1];
        d.spacing.z = (float)spacing[2];
    }
    assert_ok(isocast_volume_create(&v, &d));
    return v;
}

/* Samples of f at integer points, as doubles (x fastest). */
static double *sample_field(uint32_t nx, uint32_t ny, uint32_t nz, tu_field_fn f, void *ud)
{
    double *v = (double *)malloc(sizeof(double) * nx * ny * nz);
    uint32_t x, y, z;
    size_t i = 0;
    assert_non_null(v);
    for (z = 0; z < nz; z++)
        for (y = 0; y < ny; y++)
            for (x = 0; x < nx; x++) v[i++] = f(x, y, z, ud);
    return v;
}

typedef struct { double c[3], r; } sphere_p;
/* Signed distance, positive inside: the ball is the solid f >= 0. */
static double sphere_sdf(double x, double y, double z, void *ud)
{
    const sphere_p *p = (const sphere_p *)ud;
    double dx = x - p->c[0], dy = y - p->c[1], dz = z - p->c[2];
    return p->r - sqrt(dx * dx + dy * dy + dz * dz);
}

/* ---------------------------------------------------------------- tracer --- */

typedef struct {
    isocast_index *x;
    isocast__counters count;
    isocast__trace_ctx ctx;
    int level, prec;
} tracer;

static void tracer_init(tracer *t, isocast_volume *v, uint32_t block, double iso, int level, int prec)
{
    isocast_index_desc d = ISOCAST_INDEX_DESC_INIT;
    d.block_size = block;
    assert_ok(isocast_index_build(&t->x, v, &d));
    memset(&t->count, 0, sizeof t->count);
    isocast__trace_ctx_init(&t->ctx, t->x, iso, &t->count);
    isocast__solver_for_level(&t->ctx.solver, level);
    t->ctx.solver.precision = prec;
    t->level = level;
    t->prec = prec;
}

static void tracer_free(tracer *t) { isocast_index_release(t->x); }

/* Every normal method must give a finite unit normal at every hit. */
static void check_hit_finite(const tracer *t, const isocast__hit *hit, const double dir[3])
{
    int m, a;
    if (!isfinite(hit->t)) fail_msg("%s/%s: non-finite t %g", level_name(t->level), prec_name(t->prec), hit->t);
    for (a = 0; a < 3; a++)
        if (!(hit->local[a] >= 0.0 && hit->local[a] <= 1.0))
            fail_msg("hit local[%d] = %g outside [0,1]", a, hit->local[a]);
    for (m = ISOCAST_NORMAL_CENTRAL; m <= ISOCAST_NORMAL_INTERP_CD; m++) {
        float n[3];
        double len;
        uint8_t rgba[4];
        isocast__shading sp;
        isocast__hit_normal(t->x, m, hit, dir, n);
        len = sqrt((double)n[0] * n[0] + (double)n[1] * n[1] + (double)n[2] * n[2]);
        if (!isfinite(n[0]) || !isfinite(n[1]) || !isfinite(n[2]) || fabs(len - 1.0) > 1e-5)
            fail_msg("%s/%s: normal method %d gives (%g %g %g) at t = %.17g", level_name(t->level),
                     prec_name(t->prec), m, n[0], n[1], n[2], hit->t);
        memset(&sp, 0, sizeof sp);
        sp.surface[0] = sp.surface[1] = sp.surface[2] = 0.8;
        sp.ambient = 0.1;
        isocast__shade_diffuse(&sp, n, dir, rgba);
        assert_int_equal(rgba[3], 255);
    }
}

/* Traces a world ray from tmin; returns 1 with *hit on a hit. */
static int trace_ray(tracer *t, const double o[3], const double d[3], double tmin, isocast__hit *hit)
{
    isocast__ray ray;
    if (!isocast__ray_setup(&t->ctx, o, d, tmin, INFINITY, &ray)) return 0;
    if (!isocast__trace_standard(&t->ctx, &ray, hit)) return 0;
    check_hit_finite(t, hit, d);
    return 1;
}

/* ------------------------------------------------- long-double reference --- */

typedef struct {
    uint32_t n[3];
    double  *v;           /* the volume's samples as doubles, x fastest */
} refvol;

typedef struct {
    int         hit;
    double      t;
    uint32_t    cell[3];
    double      ta, tb;   /* the hit cell's interval along the ray */
    int         sign_change; /* the classes at ta and tb differ */
    long double gp, gpp;  /* dg/dt and d2g/dt2 at the root */
    long double scale;    /* max |corner - iso| of the hit cell */
    double      vox;      /* voxels (index-space length) per unit of t: |d| in index space */
} refhit;

static void refvol_from(refvol *R, const isocast_volume *v)
{
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    uint32_t x, y, z;
    size_t i = 0;
    assert_ok(isocast_volume_get_info(v, &info));
    memcpy(R->n, info.dims, sizeof R->n);
    R->v = (double *)malloc(sizeof(double) * info.dims[0] * info.dims[1] * info.dims[2]);
    assert_non_null(R->v);
    for (z = 0; z < R->n[2]; z++)
        for (y = 0; y < R->n[1]; y++)
            for (x = 0; x < R->n[0]; x++) assert_ok(isocast_volume_get_value(v, x, y, z, &R->v[i++]));
}

static void refvol_free(refvol *R) { free(R->v); R->v = NULL; }

static long double ref_sample(const refvol *R, uint32_t x, uint32_t y, uint32_t z)
{
    return (long double)R->v[x + (size_t)R->n[0] * (y + (size_t)R->n[1] * z)];
}

/* Corners minus iso; returns 0 if a corner is not finite (an empty cell). */
static int ref_cell(const refvol *R, const uint32_t c[3], double iso, long double g[8])
{
    int i;
    for (i = 0; i < 8; i++) {
        long double s = ref_sample(R, c[0] + (i & 1), c[1] + ((i >> 1) & 1), c[2] + ((i >> 2) & 1));
        if (!isfinite((double)s)) return 0;
        g[i] = s - (long double)iso;
    }
    return 1;
}

static long double ref_lerp3(const long double g[8], long double u, long double v, long double w)
{
    long double x00 = (1 - u) * g[0] + u * g[1], x10 = (1 - u) * g[2] + u * g[3];
    long double x01 = (1 - u) * g[4] + u * g[5], x11 = (1 - u) * g[6] + u * g[7];
    long double y0 = (1 - v) * x00 + v * x10, y1 = (1 - v) * x01 + v * x11;
    return (1 - w) * y0 + w * y1;
}

static long double ref_horner(const long double k[4], long double s) { return ((k[3] * s + k[2]) * s + k[1]) * s + k[0]; }

static int cmp_ld(const void *a, const void *b)
{
    long double x = *(const long double *)a, y = *(const long double *)b;
    return x < y ? -1 : x > y;
}

/* Cell of the point o + t d (index space), clamped to the cells. */
static void ref_cell_at(const refvol *R, const double o[3], const double d[3], long double t, uint32_t c[3])
{
    int a;
    for (a = 0; a < 3; a++) {
        long double p = (long double)o[a] + t * (long double)d[a], f = floorl(p);
        if (f < 0) f = 0;
        if (f > (long double)R->n[a] - 2) f = (long double)R->n[a] - 2;
        c[a] = (uint32_t)f;
    }
}

/* Class of the interpolant at o + t d (index space); outside in an empty cell. */
static int ref_value_inside(const refvol *R, double iso, const double o[3], const double d[3], double t)
{
    uint32_t c[3];
    long double g[8], l[3];
    int a;
    ref_cell_at(R, o, d, t, c);
    if (!ref_cell(R, c, iso, g)) return 0;
    for (a = 0; a < 3; a++) l[a] = (long double)o[a] + (long double)t * d[a] - c[a];
    return ref_lerp3(g, l[0], l[1], l[2]) >= 0;
}

/* First class change of the interpolant along the index-space ray o + t d,
 * t >= tmin, with the class at the ray's entry into [0, n-1]^3 as reference. */
static int ref_trace(const refvol *R, double iso, const double o[3], const double d[3], double tmin, refhit *out)
{
    long double t0 = tmin, t1 = INFINITY, *ts, g[8];
    size_t nts = 0, cap = 16, i;
    uint32_t c[3];
    int a, ref;
    memset(out, 0, sizeof *out);
    out->vox = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (a = 0; a < 3; a++) {
        long double hi = (long double)R->n[a] - 1;
        if (R->n[a] < 2) return 0;
        if (d[a] == 0.0) {
            if (!(o[a] >= 0.0 && (long double)o[a] <= hi)) return 0;
        } else {
            long double tn = (0 - (long double)o[a]) / d[a], tf = (hi - (long double)o[a]) / d[a];
            if (tn > tf) { long double tt = tn; tn = tf; tf = tt; }
            if (tn > t0) t0 = tn;
            if (tf < t1) t1 = tf;
        }
    }
    if (!(t1 > t0)) return 0;
    for (a = 0; a < 3; a++) cap += R->n[a];
    ts = (long double *)malloc(sizeof(long double) * cap);
    assert_non_null(ts);
    ts[nts++] = t0;
    ts[nts++] = t1;
    for (a = 0; a < 3; a++) {
        long double p0, p1, k;
        if (d[a] == 0.0) continue;
        p0 = (long double)o[a] + t0 * d[a];
        p1 = (long double)o[a] + t1 * d[a];
        if (p0 > p1) { long double tt = p0; p0 = p1; p1 = tt; }
        for (k = ceill(p0); k <= p1; k += 1) {
            long double t = (k - (long double)o[a]) / d[a];
            if (t > t0 && t < t1) ts[nts++] = t;
        }
    }
    qsort(ts, nts, sizeof *ts, cmp_ld);
    /* The reference class at t0. */
    ref_cell_at(R, o, d, t0, c);
    if (!ref_cell(R, c, iso, g)) ref = 0;
    else {
        long double l[3];
        for (a = 0; a < 3; a++) {
            l[a] = (long double)o[a] + t0 * d[a] - c[a];
            if (l[a] < 0) l[a] = 0;
            if (l[a] > 1) l[a] = 1;
        }
        ref = ref_lerp3(g, l[0], l[1], l[2]) >= 0;
    }
    for (i = 0; i + 1 < nts; i++) {
        long double ta = ts[i], tb = ts[i + 1], la[3], le[3], b[3], k[4] = {0, 0, 0, 0}, sp[4], lo, hi, ga, gb;
        long double dt = tb - ta;
        int corner, np = 0, j, above = 0, below = 1;
        if (!(tb > ta)) continue;
        ref_cell_at(R, o, d, 0.5L * (ta + tb), c);
        if (!ref_cell(R, c, iso, g)) continue;                         /* empty */
        for (corner = 0; corner < 8; corner++) {
            if (g[corner] >= 0) above = 1;
            if (g[corner] < 0) below = 0;
        }
        if (ref ? below : !above) continue;                            /* exact cull */
        for (a = 0; a < 3; a++) {
            la[a] = (long double)o[a] + ta * d[a] - c[a];
            le[a] = (long double)o[a] + tb * d[a] - c[a];
            if (d[a] == 0.0) le[a] = la[a];
            if (la[a] < 0) la[a] = 0;
            if (la[a] > 1) la[a] = 1;
            if (le[a] < 0) le[a] = 0;
            if (le[a] > 1) le[a] = 1;
            b[a] = le[a] - la[a];
        }
        /* g(s) = sum of corners * product of three linear weights */
        for (corner = 0; corner < 8; corner++) {
            long double p[4] = {1, 0, 0, 0};
            for (a = 0; a < 3; a++) {
                long double w0 = (corner >> a) & 1 ? la[a] : 1 - la[a];
                long double w1 = (corner >> a) & 1 ? b[a] : -b[a];
                long double q[4];
                q[0] = p[0] * w0;
                q[1] = p[1] * w0 + p[0] * w1;
                q[2] = p[2] * w0 + p[1] * w1;
                q[3] = p[3] * w0 + p[2] * w1;
                memcpy(p, q, sizeof q);
            }
            for (j = 0; j < 4; j++) k[j] += g[corner] * p[j];
        }
        /* split points: the roots of g' in (0,1) */
        sp[np++] = 0;
        {
            long double A = 3 * k[3], B = 2 * k[2], C = k[1];
            if (A != 0) {
                long double disc = B * B - 4 * A * C;
                if (disc >= 0) {
                    long double q = -0.5L * (B + (B >= 0 ? sqrtl(disc) : -sqrtl(disc)));
                    long double r1 = q != 0 ? C / q : 2, r2 = q / A;
                    if (r1 > r2) { long double tt = r1; r1 = r2; r2 = tt; }
                    if (r1 > 0 && r1 < 1) sp[np++] = r1;
                    if (r2 > 0 && r2 < 1 && r2 != r1) sp[np++] = r2;
                }
            } else if (B != 0) {
                long double r = -C / B;
                if (r > 0 && r < 1) sp[np++] = r;
            }
        }
        sp[np++] = 1;
        ga = ref_lerp3(g, la[0], la[1], la[2]);
        gb = ref_lerp3(g, le[0], le[1], le[2]);
        for (j = 1; j < np; j++) {
            long double s0 = sp[j - 1], s1 = sp[j];
            long double g0 = j == 1 ? ga : ref_horner(k, s0), g1 = j == np - 1 ? gb : ref_horner(k, s1), s;
            int it;
            if ((g0 >= 0) != ref) { s1 = s0; goto found; }             /* entered in the other class */
            if ((g1 >= 0) == ref) continue;
            lo = s0; hi = s1;
            for (it = 0; it < 200; it++) {
                long double mid = 0.5L * (lo + hi);
                if (!(mid > lo && mid < hi)) break;
                if ((ref_horner(k, mid) >= 0) == ref) lo = mid; else hi = mid;
            }
            s1 = hi;
        found:
            s = s1;
            out->hit = 1;
            out->t = (double)(ta + s * dt);
            memcpy(out->cell, c, sizeof c);
            out->ta = (double)ta;
            out->tb = (double)tb;
            out->sign_change = (ga >= 0) != (gb >= 0);
            out->gp = (k[1] + 2 * k[2] * s + 3 * k[3] * s * s) / dt;
            out->gpp = (2 * k[2] + 6 * k[3] * s) / (dt * dt);
            out->scale = 0;
            for (corner = 0; corner < 8; corner++)
                if (fabsl(g[corner]) > out->scale) out->scale = fabsl(g[corner]);
            free(ts);
            return 1;
        }
    }
    free(ts);
    return 0;
}

/* The exact level's bound for a reference root, in voxels: 1e-9 (double) or
 * 1e-5 (float), unless the root is ill-conditioned.  Then the attainable
 * accuracy is the evaluation noise over the slope, at most ~sqrt(noise /
 * curvature) for a double root (ACCURACY.md, finding 3). */
static double exact_tol(int prec, const refhit *r)
{
    double vox = r->vox > 0.0 ? r->vox : 1.0;
    double eps = prec == ISOCAST_PRECISION_FLOAT ? EPS_F : EPS_D;
    double base = prec == ISOCAST_PRECISION_FLOAT ? 1e-5 : 1e-9;
    double noise = 32.0 * eps * (double)r->scale;
    double gp = fabs((double)r->gp), gpp = fabs((double)r->gpp);
    double cond = gp > 0.0 ? noise / gp : INFINITY;
    double tang = gpp > 0.0 ? 4.0 * sqrt(noise / gpp) : INFINITY;
    double b = (cond < tang ? cond : tang) * vox;
    return b > base ? b : base;
}

/* The exact level's bound on a well-conditioned root. */
static double prec_tol(int prec) { return prec == ISOCAST_PRECISION_FLOAT ? 1e-5 : 1e-9; }

/* Bookkeeping of one ray set at one level and precision. */
typedef struct {
    int level, prec;
    int rays, ref_hits, hits, miss, false_hits, off01, skips;
    double max_err, max_ratio;   /* ratio: |dt| / the exact bound */
} tally;

static void tally_init(tally *s, int level, int prec)
{
    memset(s, 0, sizeof *s);
    s->level = level;
    s->prec = prec;
}

/* Compares one ray's result with the reference under the level's rules
 * (see the header comment).  linear_along: the field is linear along the ray
 * inside every cell, so even the sign-change method is exact. */
static void judge(tally *s, const char *what, int has, double t, const refhit *r, int linear_along)
{
    double err, tol, vox = r->vox > 0.0 ? r->vox : 1.0;   /* errors in voxels: |dt| * vox */
    s->rays++;
    if (r->hit) s->ref_hits++;
    if (has) s->hits++;
    if (has && !isfinite(t)) fail_msg("%s: %s/%s: non-finite t", what, level_name(s->level), prec_name(s->prec));
    if (!r->hit && has) {
        s->false_hits++;
        fail_msg("%s: %s/%s: false hit at t = %.17g (the reference has none)", what, level_name(s->level),
                 prec_name(s->prec), t);
    }
    if (!r->hit) return;
    tol = exact_tol(s->prec, r);
    if (s->level == ISOCAST_ACCURACY_FAST && !linear_along) {
        /* Neubauer takes the first cell whose entry and exit classes differ.  If
         * the reference's cell is such a cell, the hit is in it (an O(h^2
         * curvature) estimate, possibly the wrong one of three roots); if not (two
         * crossings in the cell), the ray misses or hits something further on. */
        double slack = prec_tol(s->prec) / vox + 1e-9 * fabs(r->tb);
        if (r->sign_change) {
            if (!has)
                fail_msg("%s: fast/%s misses the hit at t = %.17g although its cell changes class", what,
                         prec_name(s->prec), r->t);
            if (t < r->ta - slack || t > r->tb + slack)
                fail_msg("%s: fast/%s hit at %.17g outside the reference's cell [%.17g, %.17g] (t_ref %.17g)", what,
                         prec_name(s->prec), t, r->ta, r->tb, r->t);
            err = fabs(t - r->t) * vox;
            if (err > 0.1) s->off01++;
            if (err > s->max_err) s->max_err = err;
            return;
        }
        s->skips++;
        if (!has) { s->miss++; return; }
        if (t < r->tb - slack)
            fail_msg("%s: fast/%s hit at %.17g inside the reference's cell without a sign change [%.17g, %.17g]",
                     what, prec_name(s->prec), t, r->ta, r->tb);
        if (fabs(t - r->t) * vox > 0.1) s->off01++;
        return;
    }
    if (!has) {
        s->miss++;
        fail_msg("%s: %s/%s misses the hit at t = %.17g", what, level_name(s->level), prec_name(s->prec), r->t);
    }
    err = fabs(t - r->t) * vox;
    if (err > s->max_err) s->max_err = err;
    if (err > 0.1) s->off01++;
    if (err / tol > s->max_ratio) s->max_ratio = err / tol;
    if (s->level == ISOCAST_ACCURACY_EXACT || linear_along) {
        if (err > tol)
            fail_msg("%s: %s/%s: t = %.17g, reference %.17g, |dt| = %.3g voxel > %.3g (gp %.3Lg gpp %.3Lg)", what,
                     level_name(s->level), prec_name(s->prec), t, r->t, err, tol, r->gp, r->gpp);
    } else if (err > BALANCED_WORST) {
        fail_msg("%s: balanced/%s: t = %.17g, reference %.17g, |dt| = %.3g voxel > %.2f", what, prec_name(s->prec), t,
                 r->t, err, BALANCED_WORST);
    }
}

static void tally_print(const char *name, const tally *s)
{
    print_message("%-16s %-8s %-6s rays %5d hits %5d/%5d miss %d false %d >0.1 %d skipped %d max|dt| %.3g"
                  " (max/bound %.3g)\n", name, level_name(s->level), prec_name(s->prec), s->rays, s->hits,
                  s->ref_hits, s->miss, s->false_hits, s->off01, s->skips, s->max_err, s->max_ratio);
}

/* A random world ray from outside [0, n-1]^3 (index space = world here) aimed inside. */
static void random_ray(uint64_t *seed, const uint32_t n[3], double o[3], double d[3])
{
    double target[3], len = 0.0;
    int a, axis;
    for (a = 0; a < 3; a++) {
        double hi = (double)n[a] - 1.0;
        target[a] = 0.1 * hi + 0.8 * hi * tu_uniform(seed);
        o[a] = -0.5 * hi + 2.0 * hi * tu_uniform(seed);
    }
    axis = (int)(tu_uniform(seed) * 3.0) % 3;
    o[axis] = tu_uniform(seed) < 0.5 ? -3.0 : (double)n[axis] + 2.0;
    for (a = 0; a < 3; a++) { d[a] = target[a] - o[a]; len += d[a] * d[a]; }
    len = sqrt(len);
    for (a = 0; a < 3; a++) d[a] /= len;
}

/* Runs a ray set on one volume at every level and precision against the reference. */
typedef void (*ray_fn)(uint64_t *seed, int i, const uint32_t n[3], double o[3], double d[3], double *tmin);

static void run_set(const char *name, isocast_volume *v, double iso, int nrays, uint64_t seed0, ray_fn gen,
                    int linear_along, tally out[NLEVELS][NPREC])
{
    refvol R;
    int li, pi, i;
    refhit *refs = (refhit *)calloc((size_t)nrays, sizeof *refs);
    double (*rays)[7] = (double (*)[7])calloc((size_t)nrays, sizeof *rays);
    uint64_t seed = seed0;
    assert_non_null(refs);
    assert_non_null(rays);
    refvol_from(&R, v);
    for (i = 0; i < nrays; i++) {
        double *o = rays[i], *d = rays[i] + 3;
        rays[i][6] = 0.0;
        gen(&seed, i, R.n, o, d, &rays[i][6]);
        ref_trace(&R, iso, o, d, rays[i][6], &refs[i]);
    }
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) {
            tracer t;
            tally *s = &out[li][pi];
            tally_init(s, levels[li], precs[pi]);
            tracer_init(&t, v, 4, iso, levels[li], precs[pi]);
            for (i = 0; i < nrays; i++) {
                isocast__hit hit;
                char what[96];
                int has = trace_ray(&t, rays[i], rays[i] + 3, rays[i][6], &hit);
                snprintf(what, sizeof what, "%s ray %d", name, i);
                judge(s, what, has, has ? hit.t : 0.0, &refs[i], linear_along);
            }
            tally_print(name, s);
            tracer_free(&t);
        }
    refvol_free(&R);
    free(refs);
    free(rays);
}

static void gen_random(uint64_t *seed, int i, const uint32_t n[3], double o[3], double d[3], double *tmin)
{
    (void)i; (void)tmin;
    random_ray(seed, n, o, d);
}

/* One ray against a closed-form answer at every level and precision.
 * expect_hit < 0: the level's documented failure (asserted as such). */
typedef struct { int hit; double t; double tol_exact_d, tol_exact_f; } expect;

static void check_ray_all(const char *what, isocast_volume *v, double iso, const double o[3], const double d[3],
                          double tmin, expect e[NLEVELS][NPREC])
{
    int li, pi;
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) {
            const expect *x = &e[li][pi];
            tracer t;
            isocast__hit hit;
            int has;
            double tol = precs[pi] == ISOCAST_PRECISION_FLOAT ? x->tol_exact_f : x->tol_exact_d;
            tracer_init(&t, v, 4, iso, levels[li], precs[pi]);
            has = trace_ray(&t, o, d, tmin, &hit);
            if (has != x->hit)
                fail_msg("%s: %s/%s: %s, expected %s (t = %.17g)", what, level_name(levels[li]), prec_name(precs[pi]),
                         has ? "hit" : "no hit", x->hit ? "a hit" : "no hit", has ? hit.t : x->t);
            if (has && !(fabs(hit.t - x->t) <= tol))
                fail_msg("%s: %s/%s: t = %.17g, expected %.17g (|dt| = %.3g > %.3g)", what, level_name(levels[li]),
                         prec_name(precs[pi]), hit.t, x->t, fabs(hit.t - x->t), tol);
            print_message("%-34s %-8s %-6s %s t = %.17g  |dt| = %.3g\n", what, level_name(levels[li]),
                          prec_name(precs[pi]), has ? "hit" : "---", has ? hit.t : 0.0, has ? fabs(hit.t - x->t) : 0.0);
            tracer_free(&t);
        }
}

/* The same expectation at every level and precision. */
static void expect_all(expect e[NLEVELS][NPREC], int hit, double t, double tol_d, double tol_f)
{
    int li, pi;
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) {
            e[li][pi].hit = hit;
            e[li][pi].t = t;
            e[li][pi].tol_exact_d = tol_d;
            e[li][pi].tol_exact_f = tol_f;
        }
}

/* ================================================================= H1 ====== */

static double h1_plane(double x, double y, double z, void *ud)
{
    (void)ud;
    return 0.3 * x + 0.7 * y - 0.2 * z + 1.0;
}

/* Rays with a slope |a.d| >= 0.05: the shallower ones are the grazing case (H4, grazing sets). */
static void gen_h1(uint64_t *seed, int i, const uint32_t n[3], double o[3], double d[3], double *tmin)
{
    (void)i; (void)tmin;
    do random_ray(seed, n, o, d);
    while (fabs(0.3 * d[0] + 0.7 * d[1] - 0.2 * d[2]) < 0.05);
}

static void h1_plane_random_rays(void **state)
{
    isocast_volume *v = tu_volume_f64(6, 7, 8, h1_plane, NULL);
    const double iso = 2.345, a[3] = {0.3, 0.7, -0.2};
    tally s[NLEVELS][NPREC];
    uint64_t seed = 11;
    int i, li, pi, closed_hits = 0;
    refvol R;
    (void)state;
    /* the reference tracer against the closed form t = (iso - 1 - a.o) / (a.d) */
    refvol_from(&R, v);
    for (i = 0; i < 400; i++) {
        double o[3], d[3], ad, t, t0 = 0.0, t1 = INFINITY;
        const double hi[3] = {5, 6, 7};
        refhit r;
        int ax, inside;
        gen_h1(&seed, i, R.n, o, d, NULL);
        ad = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
        t = (iso - 1.0 - (a[0] * o[0] + a[1] * o[1] + a[2] * o[2])) / ad;
        for (ax = 0; ax < 3; ax++) {
            double tn = -o[ax] / d[ax], tf = (hi[ax] - o[ax]) / d[ax];
            if (tn > tf) { double tt = tn; tn = tf; tf = tt; }
            if (tn > t0) t0 = tn;
            if (tf < t1) t1 = tf;
        }
        inside = t1 > t0 && t > t0 && t < t1;
        ref_trace(&R, iso, o, d, 0.0, &r);
        assert_int_equal(r.hit, inside);
        if (inside) {
            closed_hits++;
            if (fabs(r.t - t) > 1e-12) fail_msg("reference %.17g, closed form %.17g", r.t, t);
        }
    }
    refvol_free(&R);
    assert_true(closed_hits > 100);
    run_set("H1 plane", v, iso, 400, 11, gen_h1, 1, s);
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) assert_int_equal(s[li][pi].hits, s[li][pi].ref_hits);
    /* A ray parallel to the plane (a.d = 0, d = a x (0,0,1) normalised), f = iso - 0.5 along it: no hit. */
    {
        double d[3] = {0.7, -0.3, 0.0}, len = sqrt(0.58), o[3];
        expect e[NLEVELS][NPREC];
        d[0] /= len; d[1] /= len;
        o[0] = -3.0; o[2] = 3.5;
        o[1] = (iso - 0.5 - 1.0 - 0.3 * o[0] + 0.2 * o[2]) / 0.7;   /* f(o) = iso - 0.5 */
        expect_all(e, 0, 0.0, 0.0, 0.0);
        check_ray_all("H1 parallel, below iso", v, iso, o, d, 0.0, e);
        o[1] += 1.0 / 0.7;                                            /* f = iso + 0.5: inside, no exit */
        check_ray_all("H1 parallel, above iso", v, iso, o, d, 0.0, e);
    }
    isocast_volume_release(v);
}

/* ================================================================= H2 ====== */

typedef struct { double x0, y0, z0; } tri_p;
static double h2_field(double x, double y, double z, void *ud)
{
    const tri_p *p = (const tri_p *)ud;
    return (x - p->x0) * (y - p->y0) * (z - p->z0);
}

static void h2_exact_trilinear(void **state)
{
    tri_p p = {2.3, 1.7, 3.1};
    isocast_volume *v = tu_volume_f64(6, 6, 6, h2_field, &p);
    tally s[NLEVELS][NPREC];
    refvol R;
    uint64_t seed = 21;
    int i, checked = 0;
    (void)state;
    /* The reference against the closed-form cubic prod(o_i + t d_i - x_i) - iso: sampled field == interpolant. */
    refvol_from(&R, v);
    for (i = 0; i < 300; i++) {
        double o[3], d[3];
        refhit r;
        random_ray(&seed, R.n, o, d);
        if (!ref_trace(&R, 0.5, o, d, 0.0, &r)) continue;
        {
            long double x = o[0] + (long double)r.t * d[0] - p.x0, y = o[1] + (long double)r.t * d[1] - p.y0,
                        z = o[2] + (long double)r.t * d[2] - p.z0;
            long double gval = x * y * z - 0.5L;
            long double slope = fabsl(d[0] * y * z + d[1] * x * z + d[2] * x * y);
            /* a root of the closed form: |g| within the slope times 1e-12 */
            if (fabsl(gval) > 1e-12L * (slope + 1e-6L)) fail_msg("reference root off the cubic: g = %Lg", gval);
            checked++;
        }
    }
    refvol_free(&R);
    assert_true(checked > 50);
    run_set("H2 trilinear", v, 0.5, 2000, 21, gen_random, 0, s);
    /* balanced: the study's worst case and a small typical error */
    assert_true(s[1][0].max_err <= BALANCED_WORST && s[1][1].max_err <= BALANCED_WORST);
    /* fast never hits what is not there and loses only paired crossings */
    assert_int_equal(s[0][0].false_hits + s[0][1].false_hits, 0);
    isocast_volume_release(v);
}

/* ================================================================= H3 ====== */

static double h3_field(double x, double y, double z, void *ud)
{
    (void)ud;
    return x == y && y == z ? 1.0 : -1.0;   /* c000 = c111 = 1, the others -1 */
}

static void h3_two_roots_in_one_cell(void **state)
{
    isocast_volume *v = tu_volume_f64(2, 2, 2, h3_field, NULL);
    const double sq3 = sqrt(3.0);
    double o[3], d[3] = {DIAG_C, DIAG_C, DIAG_C};
    double t_exp;
    expect e[NLEVELS][NPREC];
    int pi;
    (void)state;
    o[0] = o[1] = o[2] = -sq3 * DIAG_C;
    t_exp = (0.5 - sq3 / 6.0 - o[0]) / d[0];
    assert_true(fabs(t_exp - 2.0980762113533) < 1e-12);
    expect_all(e, 1, t_exp, 1e-9, 1e-5);
    for (pi = 0; pi < NPREC; pi++) {
        /* documented: g(0) = g(1) = 1, no sign change, Neubauer finds nothing */
        e[0][pi].hit = 0;
        /* balanced: Marmitt + 2 regula falsi steps, within the study's worst case */
        e[1][pi].tol_exact_d = e[1][pi].tol_exact_f = BALANCED_WORST;
    }
    check_ray_all("H3 two roots in a cell", v, 0.0, o, d, 0.0, e);
    isocast_volume_release(v);
}

/* ================================================================= H4 ====== */

static double h4_field(double x, double y, double z, void *ud)
{
    (void)ud;
    return x == y && y == z ? -3.0 : 1.0;   /* c000 = c111 = -3, the others +1: g = -3 (1 - 2s)^2 */
}

static void h4_tangent(void **state)
{
    isocast_volume *v = tu_volume_f64(2, 2, 2, h4_field, NULL);
    const double o[3] = {0.0, 0.0, 0.0}, d[3] = {DIAG_C, DIAG_C, DIAG_C};
    expect e[NLEVELS][NPREC];
    int pi;
    refhit touch;
    double tt_d, tt_f;
    (void)state;
    /* The tangent: g = -12 (s - 1/2)^2 has no slope at the root, so a solver that
     * evaluates g in precision eps only resolves it to ~sqrt(eps) (the exact
     * level's tangent bound, exact_tol: ~1.4e-7 in double, ~3.4e-3 in float). */
    memset(&touch, 0, sizeof touch);
    touch.scale = 3.0;
    touch.gp = 0.0;
    touch.gpp = 24.0 * DIAG_C * DIAG_C;
    tt_d = exact_tol(ISOCAST_PRECISION_DOUBLE, &touch);
    tt_f = exact_tol(ISOCAST_PRECISION_FLOAT, &touch);
    /* iso 0: a touch at s = 1/2 counts as a hit; Neubauer (no sign change) misses it */
    expect_all(e, 1, 0.5 / DIAG_C, tt_d, tt_f);
    for (pi = 0; pi < NPREC; pi++) e[0][pi].hit = 0;
    check_ray_all("H4 iso 0 (touch)", v, 0.0, o, d, 0.0, e);
    /* The kind, with the cell solver: a touch at the extremum s = 1/2 (balanced
     * reports the extremum itself, where g' = 0 and g evaluates to exactly 0;
     * the exact level may stop at an earlier point where g already rounds to 0). */
    {
        double g[8], a[3] = {0, 0, 0}, ee[3] = {1, 1, 1};
        isocast__solver sv;
        isocast__cell_hit ch;
        int i, li;
        for (i = 0; i < 8; i++) g[i] = h4_field(i & 1, (i >> 1) & 1, (i >> 2) & 1, NULL);
        for (li = 1; li < NLEVELS; li++)
            for (pi = 0; pi < NPREC; pi++) {
                isocast__solver_for_level(&sv, levels[li]);
                sv.precision = precs[pi];
                assert_true(isocast__intersect_cell(g, a, ee, 0, &sv, &ch));
                print_message("H4 cell solver %-8s %-6s s = %.17g touch %d\n", level_name(levels[li]),
                              prec_name(precs[pi]), ch.s, ch.touch);
                assert_true(ch.touch);
                assert_true(fabs(ch.s - 0.5) <= (precs[pi] == ISOCAST_PRECISION_FLOAT ? tt_f : tt_d) * DIAG_C);
                if (levels[li] == ISOCAST_ACCURACY_BALANCED) assert_true(ch.s == 0.5);
            }
    }
    /* iso +1e-9: no hit in double.  In float the corners minus iso, -3 - 1e-9 and
     * 1 - 1e-9, round to -3 and 1: the float solve sees the iso-0 touch (the
     * offset is below float resolution, |1e-9| << eps_f * 3): asserted as such. */
    expect_all(e, 0, 0.0, 0.0, 0.0);
    for (pi = 0; pi < NPREC; pi++)
        if (precs[pi] == ISOCAST_PRECISION_FLOAT) {
            e[1][pi].hit = e[2][pi].hit = 1;
            e[1][pi].t = e[2][pi].t = 0.5 / DIAG_C;
            e[1][pi].tol_exact_f = e[2][pi].tol_exact_f = tt_f;
        }
    check_ray_all("H4 iso +1e-9", v, 1e-9, o, d, 0.0, e);
    /* iso -1e-9: two roots 1/2 +- sqrt(1e-9/12); the first.  Float: the same
     * rounding turns it into the touch at 1/2, 9.1e-6 away (within sqrt(eps_f)). */
    expect_all(e, 1, (0.5 - sqrt(1e-9 / 12.0)) / DIAG_C, 1e-9, tt_f);
    for (pi = 0; pi < NPREC; pi++) {
        e[0][pi].hit = 0;                       /* Neubauer: g(0) = g(1) < 0 */
        e[1][pi].tol_exact_d = e[1][pi].tol_exact_f = BALANCED_WORST;
    }
    check_ray_all("H4 iso -1e-9", v, -1e-9, o, d, 0.0, e);
    /* Offsets a float solve resolves: iso +-1e-4 and 1e-3 (corner ulp 2.4e-7).  The
     * root 1/2 - sqrt(delta/12) is near-double: the exact bound is its condition
     * (evaluation noise over the slope), see exact_tol. */
    {
        static const double deltas[2] = {1e-4, 1e-3};
        int k;
        for (k = 0; k < 2; k++) {
            refhit r;
            double root = 0.5 - sqrt(deltas[k] / 12.0);
            char what[64];
            memset(&r, 0, sizeof r);
            r.scale = 3.0;
            r.gp = 24.0 * sqrt(deltas[k] / 12.0) * DIAG_C;      /* dg/dt = dg/ds * ds/dt */
            r.gpp = 24.0 * DIAG_C * DIAG_C;
            expect_all(e, 0, 0.0, 0.0, 0.0);
            snprintf(what, sizeof what, "H4 iso +%g", deltas[k]);
            check_ray_all(what, v, deltas[k], o, d, 0.0, e);
            expect_all(e, 1, root / DIAG_C, exact_tol(ISOCAST_PRECISION_DOUBLE, &r), exact_tol(ISOCAST_PRECISION_FLOAT, &r));
            for (pi = 0; pi < NPREC; pi++) {
                e[0][pi].hit = 0;
                e[1][pi].tol_exact_d = e[1][pi].tol_exact_f = BALANCED_WORST;
            }
            snprintf(what, sizeof what, "H4 iso -%g", deltas[k]);
            check_ray_all(what, v, -deltas[k], o, d, 0.0, e);
        }
    }
    isocast_volume_release(v);
}

/* ================================================================= H5 ====== */

static double field_x(double x, double y, double z, void *ud) { (void)y; (void)z; (void)ud; return x; }

static void h5_iso_on_voxel_values(void **state)
{
    isocast_volume *v32 = tu_volume_f32(8, 3, 3, field_x, NULL), *v64 = tu_volume_f64(8, 3, 3, field_x, NULL);
    isocast_volume *vols[2] = {v32, v64};
    expect e[NLEVELS][NPREC];
    int k;
    (void)state;
    for (k = 0; k < 2; k++) {
        const double o1[3] = {-2.0, 1.5, 0.5}, d1[3] = {1.0, 0.0, 0.0};
        const double o2[3] = {10.0, 1.0, 1.0}, d2[3] = {-1.0, 0.0, 0.0};
        const double o3[3] = {-2.0, 1.5, 0.5}, d3[3] = {1.0, 0.0, -0.0};
        const double o4[3] = {-2.0, 2.0, 2.0}, d4[3] = {1.0, -0.0, -0.0};   /* on the domain's edge */
        /* exact lattice values: every level lands exactly on x = 3 */
        expect_all(e, 1, 5.0, 0.0, 0.0);
        check_ray_all(k ? "H5 +x (f64)" : "H5 +x (f32)", vols[k], 3.0, o1, d1, 0.0, e);
        check_ray_all("H5 +x, -0.0 component", vols[k], 3.0, o3, d3, 0.0, e);
        check_ray_all("H5 +x on the domain edge", vols[k], 3.0, o4, d4, 0.0, e);
        expect_all(e, 1, 7.0, 0.0, 0.0);
        check_ray_all("H5 -x starting inside", vols[k], 3.0, o2, d2, 0.0, e);
        /* a slanted ray: the field is linear along it, t = (3 - o_x) / d_x */
        {
            /* (not normalised: t is in units of |d|; the hit (3, 1.2, 1.8) is inside the domain) */
            double o5[3] = {-1.0, 0.2, 0.3}, d5[3] = {0.8, 0.2, 0.3};
            expect_all(e, 1, (3.0 - o5[0]) / d5[0], 1e-12, 1e-5);
            check_ray_all("H5 slanted", vols[k], 3.0, o5, d5, 0.0, e);
        }
    }
    isocast_volume_release(v32);
    isocast_volume_release(v64);
}

/* ================================================================= H6 ====== */

static double h6_field(double x, double y, double z, void *ud) { (void)y; (void)z; (void)ud; return x < 5.0 ? x : 5.0; }

static void h6_plateau_equals_iso(void **state)
{
    isocast_volume *v = tu_volume_f32(10, 3, 3, h6_field, NULL);
    const double o1[3] = {-1.0, 1.2, 0.7}, d1[3] = {1.0, 0.0, 0.0};
    const double o2[3] = {12.0, 1.2, 0.7}, d2[3] = {-1.0, 0.0, 0.0};
    expect e[NLEVELS][NPREC];
    (void)state;
    expect_all(e, 1, 6.0, 0.0, 0.0);
    check_ray_all("H6 +x (plateau start)", v, 5.0, o1, d1, 0.0, e);
    expect_all(e, 1, 7.0, 0.0, 0.0);
    check_ray_all("H6 -x (leaves the plateau)", v, 5.0, o2, d2, 0.0, e);
    /* starting on the plateau (inside) going +x: never leaves the solid */
    {
        const double o3[3] = {6.5, 1.2, 0.7};
        expect_all(e, 0, 0.0, 0.0, 0.0);
        check_ray_all("H6 +x from the plateau", v, 5.0, o3, d1, 0.0, e);
    }
    isocast_volume_release(v);
}

/* ============================================================ H7 / H14 ====== */

static isocast_volume *make_ml(uint32_t n)
{
    isocast_generator_desc g = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    g.generator = ISOCAST_GEN_MARSCHNER_LOBB;
    g.dims[0] = g.dims[1] = g.dims[2] = n;
    g.num_threads = 1;
    assert_ok(isocast_volume_generate(&v, &g));
    return v;
}

/* The standard form (Marschner and Lobb 1994) on [-1,1]^3, r without z. */
static double ml_closed_form(double x, double y, double z)
{
    const double pi = 3.14159265358979323846, fm = 6.0, alpha = 0.25;
    double r = sqrt(x * x + y * y);
    return (1.0 - sin(pi * z / 2.0) + alpha * (1.0 + cos(2.0 * pi * fm * cos(pi * r / 2.0)))) / (2.0 * (1.0 + alpha));
}

static void h14_marschner_lobb_values(void **state)
{
    isocast_volume *v = make_ml(41);
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    double c;
    uint32_t x, y, z, bad = 0;
    (void)state;
    assert_ok(isocast_volume_get_value(v, 20, 20, 20, &c));
    assert_true(c == (double)0.6f);          /* f(centre) = (1 + 0.25 * 2) / 2.5 = 0.6, stored as float */
    assert_ok(isocast_volume_get_info(v, &info));
    assert_int_equal(info.type, ISOCAST_SCALAR_F32);
    assert_true(info.value_min >= 0.0 && info.value_max <= 1.0);
    assert_true(info.suggested_isovalue == 0.5);
    /* Every sample is the standard form (not a public-code variant: r with z, rho * r, the
     * sine's sign flipped, [-0.5, 0.5]) rounded to float. */
    for (z = 0; z < 41; z++)
        for (y = 0; y < 41; y++)
            for (x = 0; x < 41; x++) {
                double val, want = ml_closed_form(-1.0 + x / 20.0, -1.0 + y / 20.0, -1.0 + z / 20.0);
                assert_ok(isocast_volume_get_value(v, x, y, z, &val));
                if (fabs(val - want) > 1.2e-7) bad++;
            }
    assert_int_equal(bad, 0);
    isocast_volume_release(v);
}

/* Separable field g(z) + h(x, y): kxz = kyz = kxyz = 0, the cubic along most
 * rays is a quadratic plus rounding noise.  Robust levels agree with the
 * reference (exact: 1e-9 / 1e-5, balanced: <= 0.12), and each also agrees
 * with the exact level in double (the benchmark's reference). */
static void h7_h14_degenerate_cubic_marschner_lobb(void **state)
{
    isocast_volume *v = make_ml(41);
    tally s[NLEVELS][NPREC];
    const int nrays = 3000;
    int li, pi, i;
    (void)state;
    run_set("H7 ML 41^3", v, 0.5, nrays, 71, gen_random, 0, s);
    for (pi = 0; pi < NPREC; pi++) {
        assert_int_equal(s[1][pi].miss + s[1][pi].false_hits, 0);
        assert_int_equal(s[2][pi].miss + s[2][pi].false_hits, 0);
        assert_true(s[1][pi].max_err <= BALANCED_WORST);
        /* fast: wrong feature on a few % of the rays (study: neubauer1 2.7% > 0.1 voxel) */
        assert_true(s[0][pi].skips > 0);
        assert_true(s[0][pi].skips * 100 < s[0][pi].ref_hits * 10);
    }
    /* The robust levels against the exact level in double. */
    {
        uint64_t seed = 72;
        tracer ref, t;
        uint32_t n[3] = {41, 41, 41};
        tracer_init(&ref, v, 4, 0.5, ISOCAST_ACCURACY_EXACT, ISOCAST_PRECISION_DOUBLE);
        for (li = 1; li < NLEVELS; li++)
            for (pi = 0; pi < NPREC; pi++) {
                double max_err = 0.0;
                tracer_init(&t, v, 4, 0.5, levels[li], precs[pi]);
                seed = 72;
                for (i = 0; i < 1000; i++) {
                    double o[3], d[3];
                    isocast__hit h0, h1;
                    int a0, a1;
                    random_ray(&seed, n, o, d);
                    a0 = trace_ray(&ref, o, d, 0.0, &h0);
                    a1 = trace_ray(&t, o, d, 0.0, &h1);
                    assert_int_equal(a0, a1);
                    if (a0 && fabs(h0.t - h1.t) > max_err) max_err = fabs(h0.t - h1.t);
                }
                print_message("H14 vs exact/double: %-8s %-6s max |dt| %.3g\n", level_name(levels[li]),
                              prec_name(precs[pi]), max_err);
                if (levels[li] == ISOCAST_ACCURACY_EXACT)
                    assert_true(max_err <= (precs[pi] == ISOCAST_PRECISION_FLOAT ? 1e-5 : 1e-9));
                else
                    assert_true(max_err <= BALANCED_WORST);
                tracer_free(&t);
            }
        tracer_free(&ref);
    }
    isocast_volume_release(v);
}

/* ================================================================= H8 ====== */

static void gen_h8(uint64_t *seed, int i, const uint32_t n[3], double o[3], double d[3], double *tmin)
{
    static const double tiny[3] = {1e-300, 1e-310, 4.9406564584124654e-324};
    double len;
    int a;
    (void)n;
    *tmin = 0.0;
    switch (i % 10) {
    case 0:   /* on an edge: y, z integers, +x */
        o[0] = -3.0; o[1] = (double)(4 + i % 7); o[2] = (double)(5 + (i / 10) % 6);
        d[0] = 1.0; d[1] = 0.0; d[2] = 0.0;
        break;
    case 1:   /* on a face with a -0.0 component */
        o[0] = 18.0; o[1] = 3.0 + 10.0 * tu_uniform(seed); o[2] = (double)(4 + (i / 10) % 8);
        d[0] = -0.6; d[1] = 0.8; d[2] = -0.0;
        if (i % 20 == 1) d[1] = -0.8;
        break;
    case 2:   /* the diagonal through lattice corners (x = y + k = z + m) */
        o[0] = -2.0; o[1] = -2.0 + (double)((i / 10) % 3); o[2] = -2.0 + (double)((i / 10) % 2);
        d[0] = d[1] = d[2] = DIAG_C;
        break;
    case 3:   /* the anti-diagonal through corners, coming from +x */
        o[0] = 17.0; o[1] = -2.0 + (double)((i / 10) % 3); o[2] = -2.0;
        d[0] = -DIAG_C; d[1] = DIAG_C; d[2] = DIAG_C;
        break;
    case 4:   /* origin on the boundary, a 1e-300 (or subnormal: 1/d = inf) direction component */
        o[0] = 0.0; o[1] = 4.0 + 7.0 * tu_uniform(seed); o[2] = 4.0 + 7.0 * tu_uniform(seed);
        d[0] = 1.0; d[1] = tiny[(i / 10) % 3]; d[2] = i % 20 == 4 ? -tiny[(i / 10) % 3] : 0.0;
        break;
    case 5:   /* origin on the boundary y = 15 and on a lattice plane x = k, tiny component along x:
               * (k - o) * inv = 0 * inf = NaN for a subnormal */
        o[0] = (double)(4 + (i / 10) % 7); o[1] = 15.0; o[2] = 4.0 + 7.0 * tu_uniform(seed);
        if ((i / 10) % 2) o[2] = (double)(int)o[2];
        d[0] = (i / 30) % 2 ? -tiny[(i / 10) % 3] : tiny[(i / 10) % 3]; d[1] = -1.0; d[2] = 0.0;
        break;
    case 6:   /* origin inside the volume, inside a cell, random direction */
    case 7:
        for (a = 0; a < 3; a++) { o[a] = 1.0 + 13.0 * tu_uniform(seed); d[a] = tu_uniform(seed) - 0.5; }
        len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (a = 0; a < 3; a++) d[a] /= len;
        break;
    case 8:   /* origin exactly on a lattice corner inside, along an edge */
        o[0] = (double)(3 + (i / 10) % 5); o[1] = 7.0; o[2] = 8.0;
        d[0] = 0.0; d[1] = (i / 10) % 2 ? 1.0 : -1.0; d[2] = 0.0;
        break;
    default:  /* random from outside */
        random_ray(seed, n, o, d);
        break;
    }
}

static void h8_dda(void **state)
{
    sphere_p sp = {{7.3, 7.6, 7.45}, 5.2};
    isocast_volume *v = tu_volume_f64(16, 16, 16, sphere_sdf, &sp);
    tally s[NLEVELS][NPREC];
    uint64_t seed = 81;
    int i, pi;
    (void)state;
    run_set("H8 DDA", v, 0.0, 600, 81, gen_h8, 0, s);
    for (pi = 0; pi < NPREC; pi++) {
        assert_int_equal(s[1][pi].miss + s[2][pi].miss, 0);
        assert_true(s[0][pi].miss == 0);   /* a sphere of radius 5.2: no paired crossings on these rays */
    }
    /* Segments are contiguous: consecutive cells' slab intervals share their
     * boundary bit for bit and cover the ray's extent in the domain. */
    {
        tracer t;
        refvol R;
        tracer_init(&t, v, 4, 0.0, ISOCAST_ACCURACY_EXACT, ISOCAST_PRECISION_DOUBLE);
        refvol_from(&R, v);
        for (i = 0; i < 600; i++) {
            double o[3], d[3], tmin = 0.0, prev_tb = -1.0, ta, tb;
            isocast__ray ray;
            long double tt;
            int first = 1, steps = 0;
            gen_h8(&seed, i, R.n, o, d, &tmin);
            if (!isocast__ray_setup(&t.ctx, o, d, tmin, INFINITY, &ray)) continue;
            /* walk: the cell holding the point just after the current t */
            ta = ray.t0;
            while (ta < ray.t1 && steps < 200) {
                uint32_t lo[3], hi[3];
                int a;
                tt = (long double)ta;
                for (a = 0; a < 3; a++) {
                    long double p = ray.zero[a] ? (long double)ray.cc[a] + 0.5L
                                                : (long double)ray.o[a] + tt * ray.d[a];
                    long double eps = ray.zero[a] ? 0 : (ray.d[a] > 0 ? 1e-12L : -1e-12L);
                    long double f = floorl(p + eps);
                    if (f < 0) f = 0;
                    if (f > (long double)t.x->cells[a] - 1) f = (long double)t.x->cells[a] - 1;
                    lo[a] = (uint32_t)f;
                    hi[a] = lo[a] + 1;
                }
                if (!isocast__ray_box(&ray, lo, hi, &ta, &tb))
                    fail_msg("H8 ray %d: empty cell (%u %u %u) at t = %.17g", i, lo[0], lo[1], lo[2], ta);
                if (!first && ta != prev_tb)
                    fail_msg("H8 ray %d: gap/overlap %.17g -> %.17g", i, prev_tb, ta);
                if (first && ta != ray.t0) fail_msg("H8 ray %d: first cell starts at %.17g, not t0", i, ta);
                first = 0;
                prev_tb = tb;
                ta = tb;
                steps++;
            }
            assert_true(prev_tb == ray.t1);
        }
        refvol_free(&R);
        tracer_free(&t);
    }
    isocast_volume_release(v);
}

/* ================================================================= H9 ====== */

typedef struct { sphere_p s; int nan; } h9_p;
static double h9_field(double x, double y, double z, void *ud)
{
    const h9_p *p = (const h9_p *)ud;
    if (p->nan == 1 && x == 3 && y == 15 && z == 15) return NAN;
    if (p->nan == 1 && x == 4 && y == 16 && z == 16) return INFINITY;
    if (p->nan == 2 && x == 8 && y == 15 && z == 15) return NAN;       /* right next to the surface */
    if (p->nan == 2 && x == 8 && y == 16 && z == 16) return -INFINITY;
    return sphere_sdf(x, y, z, (void *)&p->s);
}

static void gen_h9(uint64_t *seed, int i, const uint32_t n[3], double o[3], double d[3], double *tmin)
{
    double len;
    (void)n; (void)tmin;
    /* from -x through the region of the NaN and the Inf, towards the sphere */
    o[0] = -5.0;
    o[1] = 13.0 + 5.0 * tu_uniform(seed);
    o[2] = 13.0 + 5.0 * tu_uniform(seed);
    d[0] = 1.0;
    d[1] = 0.2 * (tu_uniform(seed) - 0.5);
    d[2] = 0.2 * (tu_uniform(seed) - 0.5);
    if (i % 4 == 0) d[1] = d[2] = 0.0;
    len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    d[0] /= len; d[1] /= len; d[2] /= len;
}

/* Sets an int parameter and reads it back. */
static void set_checked(isocast_renderer *r, isocast_param p, int32_t value)
{
    int32_t got = -12345;
    assert_ok(isocast_renderer_set_int(r, p, value));
    assert_ok(isocast_renderer_get_int(r, p, &got));
    if (got != value) fail_msg("parameter %d: set %d, read back %d", (int)p, value, got);
}

/* A frame's mode, accuracy level and precision, set and read back. */
static void configure(isocast_renderer *r, int mode, int level, int prec)
{
    set_checked(r, ISOCAST_PARAM_RENDER_MODE, mode);
    set_checked(r, ISOCAST_PARAM_ACCURACY, level);
    set_checked(r, ISOCAST_PARAM_PRECISION, prec);
}

/* Renders a 48x48 view from -x with every channel; returns the buffers (malloc'ed). */
typedef struct { uint8_t *rgba; float *depth, *normal; uint32_t *cell; } frame;
#define H9_W 48
static void render_all(isocast_volume *v, double iso, int level, int prec, int normal_method, frame *f,
                       const double eye[3], const double target[3])
{
    isocast_index *x;
    isocast_renderer *r;
    isocast_vec3f e, tg, up = {0.0f, 0.0f, 1.0f};
    size_t n = (size_t)H9_W * H9_W;
    e.x = (float)eye[0]; e.y = (float)eye[1]; e.z = (float)eye[2];
    tg.x = (float)target[0]; tg.y = (float)target[1]; tg.z = (float)target[2];
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_renderer_create(&r, x));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, H9_W));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, H9_W));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 1));
    assert_ok(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, iso));
    configure(r, ISOCAST_MODE_HYBRID, level, prec);
    set_checked(r, ISOCAST_PARAM_NORMAL_METHOD, normal_method);
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_CHANNELS,
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_COLOR) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) |
                                       ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_NORMAL) | ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_CELL)));
    assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_EYE, e));
    assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, tg));
    assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_UP, up));
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_FOVY, 20.0f));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    f->rgba = (uint8_t *)malloc(n * 4);
    f->depth = (float *)malloc(n * sizeof(float));
    f->normal = (float *)malloc(n * 3 * sizeof(float));
    f->cell = (uint32_t *)malloc(n * sizeof(uint32_t));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_COLOR, f->rgba, n * 4));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, f->depth, n * sizeof(float)));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_NORMAL, f->normal, n * 3 * sizeof(float)));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_CELL, f->cell, n * sizeof(uint32_t)));
    isocast_renderer_release(r);
    isocast_index_release(x);
}

static void frame_free(frame *f) { free(f->rgba); free(f->depth); free(f->normal); free(f->cell); }

static int frame_check_finite(const frame *f)
{
    size_t i, hits = 0;
    for (i = 0; i < (size_t)H9_W * H9_W; i++) {
        int a;
        if (isnan(f->depth[i]) || f->depth[i] == -INFINITY) fail_msg("pixel %zu: depth %g", i, f->depth[i]);
        for (a = 0; a < 3; a++)
            if (!isfinite(f->normal[3 * i + a])) fail_msg("pixel %zu: normal %g", i, f->normal[3 * i + a]);
        if (f->depth[i] == INFINITY) {
            if (f->cell[i] != UINT32_MAX) fail_msg("pixel %zu: no depth but cell %u", i, f->cell[i]);
            continue;
        }
        hits++;
        if (f->rgba[4 * i + 3] != 255) fail_msg("pixel %zu: alpha %u on a hit", i, f->rgba[4 * i + 3]);
    }
    return (int)hits;
}

static void h9_nan_inf(void **state)
{
    h9_p clean = {{{16.2, 15.8, 16.1}, 8.0}, 0}, dirty = clean, near = clean;
    isocast_volume *vc, *vd, *vn;
    tally s[NLEVELS][NPREC];
    int li, pi, i;
    uint64_t seed;
    (void)state;
    dirty.nan = 1;
    near.nan = 2;
    vc = tu_volume_f32(32, 32, 32, h9_field, &clean);
    vd = tu_volume_f32(32, 32, 32, h9_field, &dirty);
    vn = tu_volume_f32(32, 32, 32, h9_field, &near);
    /* white box: the reference (non-finite cells empty) and bit-identical hits to the clean volume */
    run_set("H9 NaN/Inf", vd, 0.0, 400, 91, gen_h9, 0, s);
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) {
            tracer tc, td;
            tracer_init(&tc, vc, 4, 0.0, levels[li], precs[pi]);
            tracer_init(&td, vd, 4, 0.0, levels[li], precs[pi]);
            seed = 91;
            for (i = 0; i < 400; i++) {
                double o[3], d[3], tmin = 0.0;
                isocast__hit hc, hd;
                int ac, ad;
                uint32_t n3[3] = {32, 32, 32};
                gen_h9(&seed, i, n3, o, d, &tmin);
                ac = trace_ray(&tc, o, d, 0.0, &hc);
                ad = trace_ray(&td, o, d, 0.0, &hd);
                assert_int_equal(ac, ad);
                if (ac && (hc.t != hd.t || memcmp(hc.cell, hd.cell, sizeof hc.cell)))
                    fail_msg("H9 ray %d %s/%s: t %.17g vs clean %.17g", i, level_name(levels[li]),
                             prec_name(precs[pi]), hd.t, hc.t);
            }
            tracer_free(&tc);
            tracer_free(&td);
        }
    /* public renderer: no NaN in any channel, identical hits (CELL) and depths */
    {
        const double eye[3] = {-40.0, 15.5, 15.5}, target[3] = {16.0, 15.5, 15.5};
        int m;
        for (li = 0; li < NLEVELS; li++)
            for (pi = 0; pi < NPREC; pi++)
                for (m = ISOCAST_NORMAL_CENTRAL; m <= ISOCAST_NORMAL_INTERP_CD; m++) {
                    frame fc, fd, fn;
                    int hits;
                    render_all(vc, 0.0, levels[li], precs[pi], m, &fc, eye, target);
                    render_all(vd, 0.0, levels[li], precs[pi], m, &fd, eye, target);
                    render_all(vn, 0.0, levels[li], precs[pi], m, &fn, eye, target);
                    hits = frame_check_finite(&fd);
                    assert_true(hits > H9_W * H9_W / 8);
                    assert_int_equal(frame_check_finite(&fc), hits);
                    assert_true(frame_check_finite(&fn) > H9_W * H9_W / 8);
                    assert_memory_equal(fc.cell, fd.cell, sizeof(uint32_t) * H9_W * H9_W);
                    assert_memory_equal(fc.depth, fd.depth, sizeof(float) * H9_W * H9_W);
                    frame_free(&fc);
                    frame_free(&fd);
                    frame_free(&fn);
                }
    }
    isocast_volume_release(vc);
    isocast_volume_release(vd);
    isocast_volume_release(vn);
}

/* ================================================================ H10 ====== */

static void h10_uint16(void **state)
{
    enum { NX = 10, NY = 3, NZ = 3 };
    uint16_t data[NX * NY * NZ];
    isocast_volume *v;
    expect e[NLEVELS][NPREC];
    int i;
    uint64_t seed = 101;
    (void)state;
    for (i = 0; i < NX * NY * NZ; i++) data[i] = (i % NX) <= 4 ? 0 : 65535;
    v = vol_make(NX, NY, NZ, ISOCAST_SCALAR_U16, data, NULL);
    {
        const double o[3] = {-1.0, 1.5, 0.5}, d[3] = {1.0, 0.0, 0.0};
        expect_all(e, 1, 5.5, 0.0, 0.0);
        check_ray_all("H10 uint16 +x", v, 32767.5, o, d, 0.0, e);
    }
    /* slanted rays: linear along the ray in cell [4,5], t = (4.5 - o_x) / d_x */
    for (i = 0; i < 20; i++) {
        double o[3] = {-1.0, 0.2 + 1.6 * tu_uniform(&seed), 0.2 + 1.6 * tu_uniform(&seed)}, d[3], len;
        d[0] = 1.0; d[1] = 0.1 * (tu_uniform(&seed) - 0.5); d[2] = 0.1 * (tu_uniform(&seed) - 0.5);
        len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        d[0] /= len; d[1] /= len; d[2] /= len;
        expect_all(e, 1, (4.5 - o[0]) / d[0], 1e-12, 1e-5);
        check_ray_all("H10 uint16 slanted", v, 32767.5, o, d, 0.0, e);
    }
    isocast_volume_release(v);
}

/* ================================================================ H11 ====== */

static sphere_p h11_sphere = {{11.7, 12.2, 11.9}, 7.3};
static double h11_offset(double x, double y, double z, void *ud)
{
    (void)ud;
    return 1e6 + 1e-3 * sphere_sdf(x, y, z, &h11_sphere);
}

static void h11_large_offset(void **state)
{
    double *vals = sample_field(24, 24, 24, h11_offset, NULL);
    float *vals32 = (float *)malloc(sizeof(float) * 24 * 24 * 24);
    isocast_volume *v64, *v32, *vs;
    int li, pi, i, k;
    const uint32_t n[3] = {24, 24, 24};
    (void)state;
    for (k = 0; k < 24 * 24 * 24; k++) vals32[k] = (float)vals[k];
    v64 = vol_make(24, 24, 24, ISOCAST_SCALAR_F64, vals, NULL);
    v32 = vol_make(24, 24, 24, ISOCAST_SCALAR_F32, vals32, NULL);
    vs = tu_volume_f64(24, 24, 24, sphere_sdf, &h11_sphere);
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) {
            tracer ts, tv, tx, t32;
            uint64_t seed = 111;
            double max_same = 0.0, max_exact = 0.0;
            int hits = 0, bad32 = 0;
            /* same level on the sdf at iso 0; and the exact level in double on the sdf */
            tracer_init(&ts, vs, 4, 0.0, levels[li], precs[pi]);
            tracer_init(&tx, vs, 4, 0.0, ISOCAST_ACCURACY_EXACT, ISOCAST_PRECISION_DOUBLE);
            tracer_init(&tv, v64, 4, 1e6, levels[li], precs[pi]);
            tracer_init(&t32, v32, 4, 1e6, levels[li], precs[pi]);
            for (i = 0; i < 500; i++) {
                double o[3], d[3];
                isocast__hit hs, hv, hx, h32;
                int as, av, ax, a32;
                random_ray(&seed, n, o, d);
                as = trace_ray(&ts, o, d, 0.0, &hs);
                ax = trace_ray(&tx, o, d, 0.0, &hx);
                av = trace_ray(&tv, o, d, 0.0, &hv);
                a32 = trace_ray(&t32, o, d, 0.0, &h32);
                assert_int_equal(as, av);
                if (!ax) continue;
                hits++;
                if (as) {
                    if (fabs(hs.t - hv.t) > max_same) max_same = fabs(hs.t - hv.t);
                    if (fabs(hx.t - hv.t) > max_exact) max_exact = fabs(hx.t - hv.t);
                }
                if (!a32 || fabs(h32.t - hx.t) > 0.5) bad32++;
            }
            print_message("H11 %-8s %-6s same level vs sdf max |dt| %.3g, vs exact/double on the sdf %.3g;"
                          " F32 storage: %d of %d hits lost or > 0.5 voxel off\n", level_name(levels[li]),
                          prec_name(precs[pi]), max_same, max_exact, bad32, hits);
            assert_true(hits > 100);
            /* 1e-6 in double, 1e-4 in float (the offset is subtracted in double first) */
            assert_true(max_same <= (precs[pi] == ISOCAST_PRECISION_FLOAT ? 1e-4 : 1e-6));
            if (levels[li] == ISOCAST_ACCURACY_EXACT)
                assert_true(max_exact <= (precs[pi] == ISOCAST_PRECISION_FLOAT ? 1e-4 : 1e-6));
            /* Storing in float before subtracting destroys the surface (ulp(1e6) = 0.0625 >> 1e-3): asserted */
            assert_true(bad32 * 10 > hits * 9);
            tracer_free(&ts);
            tracer_free(&tv);
            tracer_free(&tx);
            tracer_free(&t32);
        }
    isocast_volume_release(v64);
    isocast_volume_release(v32);
    isocast_volume_release(vs);
    free(vals);
    free(vals32);
}

/* ================================================================ H12 ====== */

static void h12_thin_dimensions(void **state)
{
    isocast_volume *v1 = tu_volume_f32(1, 5, 5, field_x, NULL), *v2 = tu_volume_f32(2, 5, 5, field_x, NULL);
    expect e[NLEVELS][NPREC];
    int li, pi;
    (void)state;
    /* (1,5,5): no cells.  No crash and no hit, white box and through the renderer. */
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) {
            tracer t;
            isocast__hit hit;
            const double o[3] = {-1.0, 2.3, 1.7}, d[3] = {1.0, 0.0, 0.0};
            const double o2[3] = {0.0, -1.0, 1.7}, d2[3] = {0.0, 1.0, 0.0};
            tracer_init(&t, v1, 4, 0.0, levels[li], precs[pi]);
            assert_false(trace_ray(&t, o, d, 0.0, &hit));
            assert_false(trace_ray(&t, o2, d2, 0.0, &hit));
            tracer_free(&t);
        }
    {
        const double eye[3] = {-20.0, 2.0, 2.0}, target[3] = {0.0, 2.0, 2.0};
        frame f;
        render_all(v1, 0.0, ISOCAST_ACCURACY_EXACT, ISOCAST_PRECISION_DOUBLE, ISOCAST_NORMAL_CENTRAL, &f, eye, target);
        assert_int_equal(frame_check_finite(&f), 0);
        frame_free(&f);
    }
    /* (2,5,5), f = x, iso 0.25: t = 1.25 */
    {
        const double o[3] = {-1.0, 2.3, 1.7}, d[3] = {1.0, 0.0, 0.0};
        expect_all(e, 1, 1.25, 0.0, 0.0);
        check_ray_all("H12 (2,5,5) f = x", v2, 0.25, o, d, 0.0, e);
    }
    isocast_volume_release(v1);
    isocast_volume_release(v2);
}

/* ================================================================ H13 ====== */

static double h13_field(double x, double y, double z, void *ud) { (void)x; (void)y; (void)ud; return 10.0 * z; }

static void h13_anisotropic_spacing(void **state)
{
    const double sp[3] = {1.0, 1.0, 10.0};
    double *vals = sample_field(3, 3, 5, h13_field, NULL);   /* f = z_world = 10 k */
    isocast_volume *v = vol_make(3, 3, 5, ISOCAST_SCALAR_F64, vals, sp);
    const double o[3] = {0.5, 0.5, -5.0}, d[3] = {0.0, 0.0, 1.0};
    expect e[NLEVELS][NPREC];
    int li, pi;
    (void)state;
    expect_all(e, 1, 22.5, 1e-12, 1e-5);
    check_ray_all("H13 spacing (1,1,10)", v, 17.5, o, d, 0.0, e);
    /* The public API: an orthographic 1x1 image whose one ray is exactly o, d. */
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) {
            isocast_index *x;
            isocast_renderer *r;
            isocast_vec3f eye = {0.5f, 0.5f, -5.0f}, tg = {0.5f, 0.5f, 5.0f}, up = {0.0f, 1.0f, 0.0f};
            float depth;
            assert_ok(isocast_index_build(&x, v, NULL));
            assert_ok(isocast_renderer_create(&r, x));
            assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, 1));
            assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, 1));
            assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 1));
            assert_ok(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, 17.5));
            configure(r, li % 2 ? ISOCAST_MODE_HYBRID : ISOCAST_MODE_STANDARD, levels[li], precs[pi]);
            set_checked(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC);
            assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, 0.5f));
            assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_EYE, eye));
            assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, tg));
            assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_UP, up));
            assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
            assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, &depth, sizeof depth));
            if (fabs(depth - 22.5) > 1e-5) fail_msg("H13 public %s/%s: depth %.9g", level_name(levels[li]),
                                                    prec_name(precs[pi]), depth);
            isocast_renderer_release(r);
            isocast_index_release(x);
        }
    isocast_volume_release(v);
    free(vals);
}

/* Further case: spacing 1:1:100 and near-axis rays (the DDA with tiny
 * direction components after the mapping). */
static double aniso_field(double x, double y, double z, void *ud)
{
    (void)ud;
    return (x - 4.3) * (y - 5.7) * (z - 2.4);
}

static void further_anisotropic_1_1_100(void **state)
{
    const double sp[3] = {1.0, 1.0, 100.0};
    double *vals = sample_field(12, 12, 6, aniso_field, NULL);
    isocast_volume *v = vol_make(12, 12, 6, ISOCAST_SCALAR_F64, vals, sp);
    refvol R;
    uint64_t seed = 131;
    int li, pi, i, refhits = 0;
    static const double tiny[6] = {0.0, -0.0, 1e-9, -1e-6, 1e-3, 3e-2};
    (void)state;
    refvol_from(&R, v);
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) {
            tracer t;
            tally s;
            tracer_init(&t, v, 4, 0.5, levels[li], precs[pi]);
            tally_init(&s, levels[li], precs[pi]);
            seed = 131;
            for (i = 0; i < 240; i++) {
                double ow[3], dw[3], oi[3], di[3], len;
                isocast__hit hit;
                refhit r;
                int has, a;
                char what[64];
                if (i % 2 == 0) {   /* near the z axis, world units: 500 along z */
                    ow[0] = 0.5 + 10.0 * tu_uniform(&seed); ow[1] = 0.5 + 10.0 * tu_uniform(&seed); ow[2] = -50.0;
                    dw[0] = tiny[(i / 2) % 6]; dw[1] = tiny[(i / 12) % 6]; dw[2] = 1.0;
                } else {            /* near the x axis */
                    ow[0] = -5.0; ow[1] = 0.5 + 10.0 * tu_uniform(&seed); ow[2] = 10.0 + 480.0 * tu_uniform(&seed);
                    dw[0] = 1.0; dw[1] = tiny[(i / 2) % 6]; dw[2] = tiny[(i / 12) % 6];
                }
                len = sqrt(dw[0] * dw[0] + dw[1] * dw[1] + dw[2] * dw[2]);
                for (a = 0; a < 3; a++) {
                    dw[a] /= len;
                    oi[a] = ow[a] / sp[a];
                    di[a] = dw[a] / sp[a];
                }
                ref_trace(&R, 0.5, oi, di, 0.0, &r);
                if (li == 0 && pi == 0 && r.hit) refhits++;
                has = trace_ray(&t, ow, dw, 0.0, &hit);
                snprintf(what, sizeof what, "1:1:100 ray %d", i);
                judge(&s, what, has, has ? hit.t : 0.0, &r, 0);
            }
            tally_print("aniso 1:1:100", &s);
            tracer_free(&t);
        }
    assert_true(refhits > 40);
    refvol_free(&R);
    isocast_volume_release(v);
    free(vals);
}

/* ======================================================== further cases ==== */

/* The surface passes exactly through the point where the ray crosses a cell
 * face.  Integer samples and a dyadic face point make the face value exactly
 * iso for both cells (the lerp form is exact at u = 0 and 1): the hit is the
 * face crossing, with no crack (miss) and no double hit, from either side. */
typedef struct { int k; } face_p;
static double face_field(double x, double y, double z, void *ud)
{
    (void)ud;
    /* integer samples, rising along x with a per-vertex jitter of -2..2, and a kink at x = 5 */
    return 4.0 * x + (double)(((int)x * 7 + (int)y * 3 + (int)z * 5) % 5) - 2.0 + (x >= 5 ? 3.0 * (x - 5) : 0.0);
}

static void further_surface_through_face_point(void **state)
{
    isocast_volume *v = tu_volume_f64(10, 8, 8, face_field, NULL);
    refvol R;
    int li, pi, j, checked = 0, crossings = 0;
    (void)state;
    refvol_from(&R, v);
    for (j = 0; j < 48; j++) {
        /* the crossing point on the face x = 5: (5, y, z) with dyadic y, z */
        double y = 1.0 + (double)(j % 6) + 0.25 * (double)(1 + j % 3);
        double z = 1.0 + (double)(j / 6) + 0.5 * (double)(j % 2) + 0.125;
        double c[8], iso, dir[3], o[3], tf;
        int lx = 5, ly = (int)floor(y), lz = (int)floor(z), i, side;
        for (i = 0; i < 8; i++) c[i] = face_field(lx + (i & 1), ly + ((i >> 1) & 1), lz + ((i >> 2) & 1), NULL);
        iso = isocast__trilerp(c, 0.0, y - ly, z - lz);   /* exact: dyadic weights, integer corners */
        for (side = 0; side < 2; side++) {
            refhit r;
            /* direction mostly along x with dyadic components, not normalised (t is then
             * in units of |d|), so that every coordinate of the crossing is exact */
            dir[0] = side ? -1.0 : 1.0; dir[1] = 0.25; dir[2] = -0.125;
            tf = 4.0;                                      /* origin 4 units of x before the face */
            o[0] = 5.0 - dir[0] * tf; o[1] = y - dir[1] * tf; o[2] = z - dir[2] * tf;
            ref_trace(&R, iso, o, dir, 0.0, &r);
            int crossing;
            /* only where the face point is the first class change along the ray */
            if (!r.hit || r.t != tf) continue;
            checked++;
            /* a crossing (the class after the face differs from the one before it), or
             * a touch at the kink between the two cells' interpolants */
            crossing = ref_value_inside(&R, iso, o, dir, tf - 1e-6) != ref_value_inside(&R, iso, o, dir, tf + 1e-6);
            if (crossing) crossings++;
            for (li = 0; li < NLEVELS; li++)
                for (pi = 0; pi < NPREC; pi++) {
                    tracer t;
                    tally s;
                    isocast__hit hit;
                    int k;
                    tracer_init(&t, v, 4, iso, levels[li], precs[pi]);
                    tally_init(&s, levels[li], precs[pi]);
                    /* on the face point itself: the same face value in both cells, so every
                     * level finds the crossing, whichever side it comes from (the exact
                     * level in float may stop a few ulps short, where float rounding of the
                     * cubic already gives g >= 0) */
                    if (!trace_ray(&t, o, dir, 0.0, &hit))
                        fail_msg("face %d side %d %s/%s: crack (no hit), expected t = %.17g", j, side,
                                 level_name(levels[li]), prec_name(precs[pi]), tf);
                    print_message("face %2d side %d %-8s %-6s %s t - tf = %.3g\n", j, side, level_name(levels[li]),
                                  prec_name(precs[pi]), crossing ? "crossing" : "touch   ", hit.t - tf);
                    if (fabs(hit.t - tf) > prec_tol(precs[pi]))
                        fail_msg("face %d side %d %s/%s: t = %.17g, expected the face crossing %.17g", j, side,
                                 level_name(levels[li]), prec_name(precs[pi]), hit.t, tf);
                    /* at a crossing, neighbouring rays shifted by +-1e-12 .. 1e-6 across the
                     * face point hit, next to it (no crack), against the reference under the
                     * level's rules.  (At a touch they graze: below the float solve's
                     * resolution of ~6e-8 voxel a shifted ray is the same ray.) */
                    for (k = 0; k < 8 && crossing; k++) {
                        double o2[3] = {o[0], o[1], o[2]}, sh = (k & 1 ? -1.0 : 1.0) * pow(10.0, -12.0 + 2.0 * (k >> 1));
                        isocast__hit h2;
                        refhit r2;
                        int has;
                        char what[64];
                        o2[1] += sh;
                        ref_trace(&R, iso, o2, dir, 0.0, &r2);
                        has = trace_ray(&t, o2, dir, 0.0, &h2);
                        snprintf(what, sizeof what, "face %d side %d shift %g", j, side, sh);
                        judge(&s, what, has, has ? h2.t : 0.0, &r2, 0);
                    }
                    tracer_free(&t);
                }
        }
    }
    print_message("surface through a face point: %d rays checked, %d of them crossings\n", checked, crossings);
    assert_true(checked >= 40 && crossings >= 40);
    refvol_free(&R);
    isocast_volume_release(v);
}

/* Far ray origins, t ~ 1e4: the per-cell parametrisation keeps the float solve at 1e-5. */
static void gen_far(uint64_t *seed, int i, const uint32_t n[3], double o[3], double d[3], double *tmin)
{
    double target[3], len = 0.0, dist = 1e4 * (1.0 + tu_uniform(seed));
    int a;
    (void)i; (void)tmin;
    for (a = 0; a < 3; a++) {
        target[a] = 2.0 + ((double)n[a] - 5.0) * tu_uniform(seed);
        d[a] = tu_uniform(seed) - 0.5;
        len += d[a] * d[a];
    }
    len = sqrt(len);
    for (a = 0; a < 3; a++) {
        d[a] /= len;
        o[a] = target[a] - dist * d[a];
    }
}

static void further_far_origins(void **state)
{
    sphere_p sp = {{11.7, 12.2, 11.9}, 7.3};
    isocast_volume *v = tu_volume_f32(24, 24, 24, sphere_sdf, &sp);
    tally s[NLEVELS][NPREC];
    int li, pi;
    (void)state;
    run_set("far origins", v, 0.0, 400, 141, gen_far, 0, s);
    for (li = 0; li < NLEVELS; li++)
        for (pi = 0; pi < NPREC; pi++) assert_true(s[li][pi].hits > 150);
    isocast_volume_release(v);
}

/* Inclusive cull: iso == the max corner keeps the cell (and its block and
 * BONO nodes) a candidate; touching that corner from outside is a hit. */
static double spike_field(double x, double y, double z, void *ud)
{
    (void)ud;
    return x == 9 && y == 6 && z == 13 ? 1.0 : 0.0;
}

static double spike2_field(double x, double y, double z, void *ud)
{
    (void)ud;
    if (x == 9 && y == 6 && z == 13) return 0.7;
    if (x == 11 && y == 14 && z == 5) return 0.55;
    return 0.02 + 0.39 * sin(0.9 * x + 1.7 * y + 0.4 * z);
}

static void further_inclusive_cull(void **state)
{
    isocast_volume *v32 = tu_volume_f32(20, 20, 20, spike_field, NULL);
    uint8_t u8[20 * 20 * 20];
    isocast_volume *v8;
    expect e[NLEVELS][NPREC];
    int k, b;
    (void)state;
    for (k = 0; k < 20 * 20 * 20; k++) u8[k] = 0;
    u8[9 + 20 * (6 + 20 * 13)] = 200;
    v8 = vol_make(20, 20, 20, ISOCAST_SCALAR_U8, u8, NULL);
    for (b = 0; b < 2; b++) {
        isocast_volume *v = b ? v8 : v32;
        double iso = b ? 200.0 : 1.0;
        /* along the edge y = 6, z = 13: f = 1 - |x - 9| near the spike, max == iso at x = 9 */
        const double o1[3] = {-1.0, 6.0, 13.0}, d1[3] = {1.0, 0.0, 0.0};
        const double o2[3] = {9.0, 25.0, 13.0}, d2[3] = {0.0, -1.0, 0.0};
        double o3[3], d3[3] = {DIAG_C, DIAG_C, DIAG_C};
        expect_all(e, 1, 10.0, 0.0, 0.0);
        check_ray_all(b ? "cull iso == max (u8) +x" : "cull iso == max (f32) +x", v, iso, o1, d1, 0.0, e);
        expect_all(e, 1, 19.0 - 6.0 + 6.0, 0.0, 0.0);   /* enters the domain at y = 19 (t = 6), touches y = 6 */
        check_ray_all("cull iso == max -y", v, iso, o2, d2, 0.0, e);
        /* through the corner (9, 6, 13) along a diagonal: corner crossings on all three axes at once */
        o3[0] = 6.0; o3[1] = 3.0; o3[2] = 10.0;          /* exactly on the diagonal through the spike */
        {
            double tc = (9.0 - o3[0]) / d3[0];
            expect_all(e, 1, tc, 1e-9, 1e-5);
            check_ray_all("cull iso == max diagonal", v, iso, o3, d3, 0.0, e);
        }
        /* iso just above the max: nothing anywhere */
        expect_all(e, 0, 0.0, 0.0, 0.0);
        check_ray_all("cull iso > max", v, b ? 200.5 : 1.0 + 1e-7, o1, d1, 0.0, e);
    }
    isocast_volume_release(v32);
    isocast_volume_release(v8);
    /* Float data whose range does not map exactly onto the index's 16-bit codes:
     * a background in [-0.37, 0.41], a spike of 0.7f (the global max) and one of
     * 0.55f (a local max); iso == each spike's value, read back as a double. */
    {
        isocast_volume *vf = tu_volume_f32(20, 20, 20, spike2_field, NULL);
        double iso_a, iso_b;
        const double o1[3] = {-1.0, 6.0, 13.0}, d1[3] = {1.0, 0.0, 0.0};
        const double o4[3] = {-1.0, 14.0, 5.0};
        assert_ok(isocast_volume_get_value(vf, 9, 6, 13, &iso_a));
        assert_ok(isocast_volume_get_value(vf, 11, 14, 5, &iso_b));
        expect_all(e, 1, 10.0, 0.0, 0.0);
        check_ray_all("cull iso == global max (f32)", vf, iso_a, o1, d1, 0.0, e);
        expect_all(e, 1, 12.0, 0.0, 0.0);
        check_ray_all("cull iso == local max (f32)", vf, iso_b, o4, d1, 0.0, e);
        expect_all(e, 0, 0.0, 0.0, 0.0);
        check_ray_all("cull iso > global max (f32)", vf, nextafter(iso_a, 1.0), o1, d1, 0.0, e);
        isocast_volume_release(vf);
    }
}

/* Scale invariance: the closed-solid rule does not change when the field and
 * the isovalue are multiplied by c > 0, so V = c * f at iso 0 must give the
 * hits of f at every level, for any c a double holds comfortably.  (Not in
 * ACCURACY.md.  Physical data in SI units, 1e-27 kg/m^3 densities or 1e20
 * particle counts, reach the float solve after the double subtraction of iso
 * with their magnitude intact.)  Fields: the sphere sdf (random rays), the H2
 * product field minus 0.5 (strongly curved: paired crossings in one cell, so
 * the extrema isolation matters), and the H3 cell (found only via g' = 0). */
static double scale_c;
static int scale_field_id;
static double scaled_field(double x, double y, double z, void *ud)
{
    static const tri_p p = {2.3, 1.7, 3.1};
    (void)ud;
    switch (scale_field_id) {
    case 0:  return scale_c * sphere_sdf(x, y, z, &h11_sphere);
    case 1:  return scale_c * (h2_field(x, y, z, (void *)&p) - 0.5);
    default: return scale_c * h3_field(x, y, z, NULL);
    }
}

static void further_scale_invariance(void **state)
{
    static const uint32_t sizes[3] = {24, 6, 2};
    double scales[61];
    int k, li, pi, i, f, failures = 0;
    (void)state;
    for (k = 0; k < 61; k++) {         /* every power of ten, 1e-30 .. 1e30 */
        char lit[16];
        snprintf(lit, sizeof lit, "1e%d", k - 30);
        scales[k] = strtod(lit, NULL);
    }
    for (f = 0; f < 3; f++) {
        const uint32_t n[3] = {sizes[f], sizes[f], sizes[f]};
        isocast_volume *v1;
        scale_field_id = f;
        scale_c = 1.0;
        v1 = tu_volume_f64(n[0], n[1], n[2], scaled_field, NULL);
        for (k = 0; k < (int)(sizeof scales / sizeof scales[0]); k++) {
            isocast_volume *v;
            scale_c = scales[k];
            v = tu_volume_f64(n[0], n[1], n[2], scaled_field, NULL);
            for (li = 0; li < NLEVELS; li++)
                for (pi = 0; pi < NPREC; pi++) {
                    tracer ts, tv;
                    uint64_t seed = 151;
                    int hits = 0, differ = 0, nrays = f == 2 ? 1 : 1000;
                    double max_dt = 0.0;
                    tracer_init(&ts, v1, 4, 0.0, levels[li], precs[pi]);
                    tracer_init(&tv, v, 4, 0.0, levels[li], precs[pi]);
                    for (i = 0; i < nrays; i++) {
                        double o[3], d[3];
                        isocast__hit hs, hv;
                        int as, av;
                        if (f == 2) {   /* the H3 ray */
                            o[0] = o[1] = o[2] = -sqrt(3.0) * DIAG_C;
                            d[0] = d[1] = d[2] = DIAG_C;
                        } else {
                            random_ray(&seed, n, o, d);
                        }
                        as = trace_ray(&ts, o, d, 0.0, &hs);
                        av = trace_ray(&tv, o, d, 0.0, &hv);
                        if (as) hits++;
                        if (as != av) { differ++; continue; }
                        if (as && fabs(hs.t - hv.t) > max_dt) max_dt = fabs(hs.t - hv.t);
                    }
                    /* the same algorithm on scaled numbers: agreement to rounding, 1e-6 / 1e-4 */
                    if (differ || max_dt > (precs[pi] == ISOCAST_PRECISION_FLOAT ? 1e-4 : 1e-6)) {
                        failures++;
                        print_message("SCALE field %d c = %g %-8s %-6s: %d of %d rays differ in hit/miss, max |dt| %.3g"
                                      "  <-- FAIL\n", f, scales[k], level_name(levels[li]), prec_name(precs[pi]),
                                      differ, nrays, max_dt);
                    }
                    tracer_free(&ts);
                    tracer_free(&tv);
                }
            isocast_volume_release(v);
        }
        isocast_volume_release(v1);
    }
    /* The float solve squares the cubic's coefficients (extrema isolation),
     * which underflowed below ~3e-24 and overflowed above ~1.5e18 although
     * float still held the corners; paired crossings were then lost.  The
     * solve now scales the corners by a power of two first (intersect.c):
     * no magnitude a double holds comfortably may change a hit. */
    assert_int_equal(failures, 0);
}

/* The methods no accuracy level uses, through the public API (method and
 * steps set and read back), against the long-double reference of the
 * interpolant.  An orthographic view; the test rebuilds each pixel's ray
 * (isocast__camera_ray: the ray, not the solve, is white box here) and
 * traces it with ref_trace.  What each method must do:
 *   LINEAR     where the reference's crossing cell changes class between its
 *              entry and exit, the secant of that cell's end values, exactly
 *              (computed here from the reference's cell ends);
 *   NEUBAUER   there, a hit inside that cell, never worse as steps grow,
 *              and converged (1e-5 voxel) at 64 steps;
 *   MARMITT    every reference hit (extrema isolation finds paired
 *              crossings too), never worse as steps grow, converged at 12;
 * no method ever hits where the reference has nothing.  Depths are read as
 * floats: 4e-6 of rounding (depths below 40) is allowed throughout. */
typedef struct { int method, steps; } method_case;

#define MV_W 40
#define DEPTH_ROUND 4e-6

static double ref_interp_at(const refvol *R, double iso, const refhit *h, const double o[3], const double d[3], double t)
{
    long double g[8], l[3];
    int a;
    if (!ref_cell(R, h->cell, iso, g)) return NAN;
    for (a = 0; a < 3; a++) {
        l[a] = (long double)o[a] + (long double)t * d[a] - h->cell[a];
        if (l[a] < 0) l[a] = 0;
        if (l[a] > 1) l[a] = 1;
    }
    return (double)ref_lerp3(g, l[0], l[1], l[2]);
}

static void method_view(isocast_volume *v, double iso, const method_case *mc, int mode, int prec, float *depth,
                        const double eye[3], const double target[3], double ortho_h)
{
    isocast_index *x;
    isocast_renderer *r;
    isocast_vec3f e, tg, up = {0.0f, 0.0f, 1.0f};
    double got;
    e.x = (float)eye[0]; e.y = (float)eye[1]; e.z = (float)eye[2];
    tg.x = (float)target[0]; tg.y = (float)target[1]; tg.z = (float)target[2];
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_renderer_create(&r, x));
    set_checked(r, ISOCAST_PARAM_IMAGE_WIDTH, MV_W);
    set_checked(r, ISOCAST_PARAM_IMAGE_HEIGHT, MV_W);
    set_checked(r, ISOCAST_PARAM_NUM_THREADS, 2);
    set_checked(r, ISOCAST_PARAM_RENDER_MODE, mode);
    set_checked(r, ISOCAST_PARAM_PRECISION, prec);
    set_checked(r, ISOCAST_PARAM_INTERSECT_METHOD, mc->method);
    set_checked(r, ISOCAST_PARAM_INTERSECT_STEPS, mc->steps);
    set_checked(r, ISOCAST_PARAM_CHANNELS, ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH));
    set_checked(r, ISOCAST_PARAM_CAMERA_PROJECTION, ISOCAST_PROJECTION_ORTHOGRAPHIC);
    assert_ok(isocast_renderer_set_double(r, ISOCAST_PARAM_ISOVALUE, iso));
    assert_ok(isocast_renderer_get_double(r, ISOCAST_PARAM_ISOVALUE, &got));
    assert_true(got == iso);
    assert_ok(isocast_renderer_set_float(r, ISOCAST_PARAM_CAMERA_ORTHO_HEIGHT, (float)ortho_h));
    assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_EYE, e));
    assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_TARGET, tg));
    assert_ok(isocast_renderer_set_vec3(r, ISOCAST_PARAM_CAMERA_UP, up));
    assert_ok(isocast_renderer_render_sync(r, NULL, NULL));
    assert_ok(isocast_renderer_read_channel(r, ISOCAST_CHANNEL_DEPTH, depth, sizeof(float) * MV_W * MV_W));
    /* the method and steps are still what was set after the frame */
    set_checked(r, ISOCAST_PARAM_INTERSECT_METHOD, mc->method);
    isocast_renderer_release(r);
    isocast_index_release(x);
}

static void check_methods_on(const char *name, isocast_volume *v, double iso, const double eye[3],
                             const double target[3], double ortho_h)
{
    static const method_case cases[] = {
        {ISOCAST_INTERSECT_LINEAR, 0},   {ISOCAST_INTERSECT_NEUBAUER, 2}, {ISOCAST_INTERSECT_NEUBAUER, 4},
        {ISOCAST_INTERSECT_NEUBAUER, 8}, {ISOCAST_INTERSECT_NEUBAUER, 64}, {ISOCAST_INTERSECT_MARMITT, 1},
        {ISOCAST_INTERSECT_MARMITT, 3},  {ISOCAST_INTERSECT_MARMITT, 6},  {ISOCAST_INTERSECT_MARMITT, 12}};
    enum { NC = sizeof cases / sizeof cases[0], NPX = MV_W * MV_W };
    const double eyed[3] = {(float)eye[0], (float)eye[1], (float)eye[2]};
    const double tgd[3] = {(float)target[0], (float)target[1], (float)target[2]}, upd[3] = {0.0, 0.0, 1.0};
    static refhit ref[NPX];
    static double org[NPX][3], dir[NPX][3];
    static float depth[NC][NPX];
    isocast__camera cam;
    refvol R;
    int pi, k, i, ref_hits = 0, sign_hits = 0;
    refvol_from(&R, v);
    assert_ok(isocast__camera_setup(&cam, ISOCAST_PROJECTION_ORTHOGRAPHIC, eyed, tgd, upd, 30.0,
                                    (double)(float)ortho_h, MV_W, MV_W));
    for (i = 0; i < NPX; i++) {
        isocast__camera_ray(&cam, i % MV_W, i / MV_W, org[i], dir[i]);
        ref_trace(&R, iso, org[i], dir[i], 0.0, &ref[i]);
        ref_hits += ref[i].hit;
        sign_hits += ref[i].hit && ref[i].sign_change;
    }
    print_message("# %s: %d of %d rays hit the interpolant, %d in a cell that changes class\n", name, ref_hits, NPX,
                  sign_hits);
    assert_true(sign_hits > NPX / 5);
    for (pi = 0; pi < NPREC; pi++) {
        double tol_prec = precs[pi] == ISOCAST_PRECISION_FLOAT ? 2e-5 : DEPTH_ROUND;
        double max_err[NC];
        for (k = 0; k < NC; k++) {
            method_view(v, iso, &cases[k], k % 2 ? ISOCAST_MODE_HYBRID : ISOCAST_MODE_STANDARD, precs[pi], depth[k],
                        eye, target, ortho_h);
            max_err[k] = 0.0;
        }
        for (i = 0; i < NPX; i++) {
            const refhit *h = &ref[i];
            double prev_err = INFINITY;
            int prev_method = 0;
            for (k = 0; k < NC; k++) {
                const method_case *mc = &cases[k];
                int has = depth[k][i] != INFINITY;
                double t = depth[k][i], err = has && h->hit ? fabs(t - h->t) : INFINITY;
                char what[96];
                snprintf(what, sizeof what, "%s %s, method %d steps %d, pixel %d", name, prec_name(precs[pi]),
                         mc->method, mc->steps, i);
                if (has && !h->hit) fail_msg("%s: hit at %.9g where the interpolant has none", what, t);
                if (!h->hit) continue;
                if (mc->method == ISOCAST_INTERSECT_MARMITT) {
                    if (!has) fail_msg("%s misses the crossing at %.9g", what, h->t);
                } else if (h->sign_change) {
                    if (!has) fail_msg("%s misses the crossing at %.9g in a cell that changes class", what, h->t);
                    if (t < h->ta - tol_prec || t > h->tb + tol_prec)
                        fail_msg("%s: hit %.9g outside the crossing's cell [%.9g, %.9g]", what, t, h->ta, h->tb);
                } else {
                    /* two crossings in the cell: nothing there, maybe a later hit */
                    if (has && t < h->tb - tol_prec) fail_msg("%s: hit %.9g before the cell's end %.9g", what, t, h->tb);
                    continue;
                }
                if (mc->method == ISOCAST_INTERSECT_LINEAR) {
                    double ga = ref_interp_at(&R, iso, h, org[i], dir[i], h->ta);
                    double gb = ref_interp_at(&R, iso, h, org[i], dir[i], h->tb);
                    double secant = h->ta + (h->tb - h->ta) * ga / (ga - gb);
                    if (fabs(t - secant) > tol_prec)
                        fail_msg("%s: %.9g, the cell's secant is %.9g (root %.9g)", what, t, secant, h->t);
                }
                if (err > max_err[k]) max_err[k] = err;
                /* more steps of one method never do worse (beyond the depth's rounding) */
                if (mc->method == prev_method && err > prev_err + 2.0 * tol_prec)
                    fail_msg("%s: |dt| %.3g, worse than %.3g with fewer steps", what, err, prev_err);
                prev_method = mc->method;
                prev_err = err;
            }
        }
        for (k = 0; k < NC; k++)
            print_message("# %s %-6s method %d steps %2d: max |dt| %.3g voxel\n", name, prec_name(precs[pi]),
                          cases[k].method, cases[k].steps, max_err[k]);
        assert_true(max_err[4] <= 1e-5 + tol_prec);     /* NEUBAUER, 64 steps */
        assert_true(max_err[8] <= 1e-5 + tol_prec);     /* MARMITT, 12 steps */
        assert_true(max_err[0] > 1e-3);                 /* LINEAR alone is visibly coarse here */
    }
    refvol_free(&R);
}

static void further_non_level_methods(void **state)
{
    static const tri_p p = {2.3, 1.7, 3.1};
    const double eye1[3] = {-6.0, -4.5, 9.0}, target1[3] = {3.5, 3.5, 3.5};
    const double eye2[3] = {-9.0, 30.0, 25.0}, target2[3] = {11.7, 12.2, 11.9};
    isocast_volume *v;
    (void)state;
    /* the product field is trilinear: the interpolant is the field, and each
     * ray meets a single cubic, with paired crossings in some cells */
    v = tu_volume_f64(8, 8, 8, h2_field, (void *)&p);
    check_methods_on("product", v, 0.5, eye1, target1, 11.0);
    isocast_volume_release(v);
    v = tu_volume_f64(24, 24, 24, sphere_sdf, &h11_sphere);
    check_methods_on("sphere", v, 0.0, eye2, target2, 17.0);
    isocast_volume_release(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(h1_plane_random_rays),
        cmocka_unit_test(h2_exact_trilinear),
        cmocka_unit_test(h3_two_roots_in_one_cell),
        cmocka_unit_test(h4_tangent),
        cmocka_unit_test(h5_iso_on_voxel_values),
        cmocka_unit_test(h6_plateau_equals_iso),
        cmocka_unit_test(h7_h14_degenerate_cubic_marschner_lobb),
        cmocka_unit_test(h8_dda),
        cmocka_unit_test(h9_nan_inf),
        cmocka_unit_test(h10_uint16),
        cmocka_unit_test(h11_large_offset),
        cmocka_unit_test(h12_thin_dimensions),
        cmocka_unit_test(h13_anisotropic_spacing),
        cmocka_unit_test(h14_marschner_lobb_values),
        cmocka_unit_test(further_surface_through_face_point),
        cmocka_unit_test(further_far_origins),
        cmocka_unit_test(further_inclusive_cull),
        cmocka_unit_test(further_anisotropic_1_1_100),
        cmocka_unit_test(further_scale_invariance),
        cmocka_unit_test(further_non_level_methods),
    };
    return cmocka_run_group_tests_name("hardcases", tests, NULL, NULL);
}
