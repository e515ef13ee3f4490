/* test_intersect_wb.c - the traversal and the cell solver against closed forms
 * (white box: traces single rays in double precision). */
#include "testutil.h"
#include "isocast_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct { double x0, y0, z0; } tri_params;

static double trilinear_field(double x, double y, double z, void *ud)
{
    const tri_params *p = (const tri_params *)ud;
    return (x - p->x0) * (y - p->y0) * (z - p->z0);
}

static double plane_x(double x, double y, double z, void *ud) { (void)y; (void)z; (void)ud; return x; }

typedef struct { isocast_index *x; isocast__counters count; isocast__trace_ctx ctx; } tracer;

static void tracer_init(tracer *t, isocast_volume *v, uint32_t block, double iso, int steps)
{
    isocast_index_desc d = ISOCAST_INDEX_DESC_INIT;
    d.block_size = block;
    assert_ok(isocast_index_build(&t->x, v, &d));
    memset(&t->count, 0, sizeof t->count);
    isocast__trace_ctx_init(&t->ctx, t->x, iso, &t->count);
    t->ctx.solver.steps = steps;
}

static int trace(tracer *t, const double o[3], const double d[3], double *t_hit)
{
    isocast__ray ray;
    isocast__hit hit;
    if (!isocast__ray_setup(&t->ctx, o, d, 0.0, INFINITY, &ray)) return 0;
    if (!isocast__trace_standard(&t->ctx, &ray, &hit)) return 0;
    *t_hit = hit.t;
    return 1;
}

/* The first class change of the cubic prod(o_i + t d_i - x_i) - iso on [t0, t1],
 * by splitting at the derivative's roots and bisecting in long double. */
static int reference_root(const tri_params *p, double iso, const double o[3], const double d[3], double t0,
                          double t1, double *out)
{
    long double a0 = o[0] - p->x0, a1 = o[1] - p->y0, a2 = o[2] - p->z0;
    long double k3 = (long double)d[0] * d[1] * d[2];
    long double k2 = a0 * d[1] * d[2] + d[0] * a1 * d[2] + d[0] * d[1] * a2;
    long double k1 = a0 * a1 * d[2] + a0 * d[1] * a2 + d[0] * a1 * a2;
    long double k0 = a0 * a1 * a2 - iso;
    long double pts[4], A = 3 * k3, B = 2 * k2, C = k1, disc = B * B - 4 * A * C;
    int n = 0, i, ref;
#define G(t) (((k3 * (t) + k2) * (t) + k1) * (t) + k0)
    pts[n++] = t0;
    if (A != 0 && disc >= 0) {
        long double r1 = (-B - sqrtl(disc)) / (2 * A), r2 = (-B + sqrtl(disc)) / (2 * A);
        if (r1 > r2) { long double tmp = r1; r1 = r2; r2 = tmp; }
        if (r1 > t0 && r1 < t1) pts[n++] = r1;
        if (r2 > t0 && r2 < t1) pts[n++] = r2;
    } else if (A == 0 && B != 0) {
        long double r = -C / B;
        if (r > t0 && r < t1) pts[n++] = r;
    }
    pts[n++] = t1;
    ref = G((long double)t0) >= 0;
    for (i = 1; i < n; i++) {
        long double lo = pts[i - 1], hi = pts[i];
        int k;
        if ((G(hi) >= 0) == ref) continue;
        for (k = 0; k < 200; k++) {
            long double mid = 0.5L * (lo + hi);
            if ((G(mid) >= 0) == ref) lo = mid; else hi = mid;
        }
        *out = (double)hi;
        return 1;
    }
    return 0;
#undef G
}

/* Entry into [0, n-1]^3 by the slab method. */
static int domain(const double o[3], const double d[3], double hi, double *t0, double *t1)
{
    int a;
    *t0 = 0.0; *t1 = INFINITY;
    for (a = 0; a < 3; a++) {
        double tn = (0.0 - o[a]) / d[a], tf = (hi - o[a]) / d[a];
        if (tn > tf) { double tmp = tn; tn = tf; tf = tmp; }
        if (tn > *t0) *t0 = tn;
        if (tf < *t1) *t1 = tf;
    }
    return *t1 > *t0;
}

static void random_ray(uint64_t *seed, double n, double o[3], double d[3])
{
    double target[3], len = 0.0;
    int a;
    for (a = 0; a < 3; a++) {
        double u = tu_uniform(seed), w = tu_uniform(seed);
        target[a] = 0.5 + (n - 2.0) * u;
        o[a] = -0.5 * n + 2.0 * n * w;
    }
    /* Push the origin outside the box along a random axis. */
    o[(int)(tu_uniform(seed) * 3.0) % 3] = tu_uniform(seed) < 0.5 ? -5.0 : n + 4.0;
    for (a = 0; a < 3; a++) { d[a] = target[a] - o[a]; len += d[a] * d[a]; }
    len = sqrt(len);
    for (a = 0; a < 3; a++) d[a] /= len;
}

/* f = (x-2.3)(y-1.7)(z-3.1) is its own trilinear interpolant: the hit must be the cubic's first root. */
static void trilinear_field_matches_closed_form(void **state)
{
    tri_params p = {2.3, 1.7, 3.1};
    isocast_volume *v = tu_volume_f64(8, 8, 8, trilinear_field, &p);
    uint64_t seed = 1234;
    const double iso = 0.5;
    int b, i, hits = 0, conv, worse = 0, n_err = 0;
    double max_err = 0.0;
    (void)state;
    for (conv = 1; conv >= 0; conv--)
        for (b = 4; b <= 8; b += 4) {
            tracer t;
            tracer_init(&t, v, (uint32_t)b, iso, conv ? 0 : 2);
            for (i = 0; i < 3000; i++) {
                double o[3], d[3], t0, t1, ref = 0.0, got = 0.0;
                int has_ref, has;
                random_ray(&seed, 8.0, o, d);
                has_ref = domain(o, d, 7.0, &t0, &t1) && reference_root(&p, iso, o, d, t0, t1, &ref);
                has = trace(&t, o, d, &got);
                assert_int_equal(has, has_ref);
                if (!has) continue;
                hits++;
                if (!conv) {                 /* two regula falsi steps: approximate */
                    double err = fabs(got - ref);
                    n_err++;
                    if (err > 1e-2) worse++;
                    if (err > max_err) max_err = err;
                    continue;
                }
                if (fabs(got - ref) > 1e-6)
                    fail_msg("ray %d: t = %.17g, reference %.17g (conv %d, block %d) o=(%.17g,%.17g,%.17g) d=(%.17g,%.17g,%.17g)", i, got, ref, conv, b, o[0],o[1],o[2],d[0],d[1],d[2]);
            }
            isocast_index_release(t.x);
        }
    assert_true(hits > 1000);
    /* Marmitt with two steps on this strongly curved field: about 10% of hits
     * are more than 1e-2 voxel off, none beyond 0.15 (the study's worst case). */
    print_message("balanced: %d of %d hits off by more than 1e-2, max %.3g\n", worse, n_err, max_err);
    assert_true(worse * 100 < n_err * 15);
    assert_true(max_err < 0.15);
    isocast_volume_release(v);
}

/* f = x: a flat plane; starting inside (f >= iso at entry) the hit is the exit from the solid. */
static void plane_and_start_class(void **state)
{
    isocast_volume *v = tu_volume_f32(8, 3, 3, plane_x, NULL);
    tracer t;
    double o1[3] = {-2.0, 1.5, 0.5}, d1[3] = {1.0, 0.0, 0.0};
    double o2[3] = {10.0, 1.0, 1.0}, d2[3] = {-1.0, 0.0, 0.0};
    double o3[3] = {-2.0, 1.5, 0.5}, d3[3] = {1.0, 0.0, -0.0};
    double got = 0.0;
    (void)state;
    tracer_init(&t, v, 4, 3.0, 0);
    assert_true(trace(&t, o1, d1, &got));
    assert_true(got == 5.0);                     /* iso on the lattice: exactly at x = 3 */
    assert_true(trace(&t, o2, d2, &got));
    assert_true(got == 7.0);                     /* enters at x = 7 inside, leaves the solid at x = 3 */
    assert_true(trace(&t, o3, d3, &got));
    assert_true(got == 5.0);                     /* -0.0 direction component */
    isocast_index_release(t.x);
    tracer_init(&t, v, 4, 100.0, 0);
    assert_false(trace(&t, o1, d1, &got));
    isocast_index_release(t.x);
    isocast_volume_release(v);
}

/* A ray that starts exactly on the surface, in a cell with non-dyadic corners:
 * iso is the interpolant at the start point, so f - iso is 0 there while the
 * solver's (c - iso) interpolant rounds to either side.  Heading up the
 * gradient for a hundredth of a voxel, the field only rises: the start class
 * and the solver must agree, so no crossing out of the solid (ref inside)
 * may be reported, at every level and precision. */
static double corner_field(double x, double y, double z, void *ud)
{
    const double *c = (const double *)ud;
    return c[(int)x + 2 * (int)y + 4 * (int)z];
}

static void start_on_the_surface(void **state)
{
    static const int levels[3] = {ISOCAST_ACCURACY_FAST, ISOCAST_ACCURACY_BALANCED, ISOCAST_ACCURACY_EXACT};
    uint64_t seed = 20261217;
    int tried = 0, k, i;
    (void)state;
    for (k = 0; k < 400; k++) {
        double c[8], p[3], g[3], len = 0.0, iso;
        isocast_volume *v;
        isocast_index *x;
        int a, lv, prec;
        for (i = 0; i < 8; i++) c[i] = tu_uniform(&seed);
        for (a = 0; a < 3; a++) p[a] = 0.1 + 0.8 * tu_uniform(&seed);
        isocast__trilinear_gradient(c, p[0], p[1], p[2], g);
        for (a = 0; a < 3; a++) len += g[a] * g[a];
        len = sqrt(len);
        if (len < 0.2) continue;                      /* a flat cell: curvature could win */
        for (a = 0; a < 3; a++) g[a] /= len;
        iso = isocast__trilerp(c, p[0], p[1], p[2]);
        v = tu_volume_f64(2, 2, 2, corner_field, c);
        assert_ok(isocast_index_build(&x, v, NULL));
        for (lv = 0; lv < 3; lv++)
            for (prec = ISOCAST_PRECISION_FLOAT; prec <= ISOCAST_PRECISION_DOUBLE; prec++) {
                isocast__counters count;
                isocast__trace_ctx ctx;
                isocast__ray ray;
                isocast__hit hit;
                memset(&count, 0, sizeof count);
                isocast__trace_ctx_init(&ctx, x, iso, &count);
                isocast__solver_for_level(&ctx.solver, levels[lv]);
                ctx.solver.precision = prec;
                assert_true(isocast__ray_setup(&ctx, p, g, 0.0, 0.01, &ray));
                assert_true(ray.t0 == 0.0);
                if (isocast__trace_standard(&ctx, &ray, &hit) && hit.ref)
                    fail_msg("case %d, level %d, precision %d: a crossing out of the solid at t = %g on a rising field",
                             k, levels[lv], prec, hit.t);
                tried++;
            }
        isocast_index_release(x);
        isocast_volume_release(v);
    }
    assert_true(tried > 1000);
}

/* Float solves that cannot hold a cell's range: seven corners -1e-50 and one
 * +1 (iso 0).  In float the seven round to -0.0, which is inside (f >= iso),
 * though every point of the three faces through corner 0 is outside; such
 * cells are solved in double.  A segment in the face z = 0 (all outside)
 * starting outside must find no crossing, and the class there is outside. */
static void float_underflow_keeps_the_class(void **state)
{
    const double g[8] = {-1e-50, -1e-50, -1e-50, -1e-50, -1e-50, -1e-50, -1e-50, 1.0};
    static const int levels[3] = {ISOCAST_ACCURACY_FAST, ISOCAST_ACCURACY_BALANCED, ISOCAST_ACCURACY_EXACT};
    uint64_t seed = 99;
    int lv, k;
    (void)state;
    for (lv = 0; lv < 3; lv++)
        for (k = 0; k < 200; k++) {
            isocast__solver sv;
            isocast__cell_hit ch;
            double a[3], e[3];
            a[0] = tu_uniform(&seed); a[1] = tu_uniform(&seed); a[2] = 0.0;
            e[0] = tu_uniform(&seed); e[1] = tu_uniform(&seed); e[2] = 0.0;
            isocast__solver_for_level(&sv, levels[lv]);
            sv.precision = ISOCAST_PRECISION_FLOAT;
            assert_int_equal(isocast__class_at(g, a, &sv), 0);
            if (isocast__intersect_cell(g, a, e, 0, &sv, &ch))
                fail_msg("level %d: a crossing at s = %g in the all-outside face z = 0", levels[lv], ch.s);
        }
}

/* Magnitudes where the float solve's squares overflow or underflow unless the
 * corners are scaled: c000 = c111 = -m, c100 = c010 = c001 = +m, the rest 0
 * (B = 18 m in the extrema step), for m = 2^40 .. 2^70 and 2^-70 .. 2^-40 in
 * eighths of an octave (the unscaled float squares overflow for m in
 * 1.02e18 .. 1.15e18, just below 2^60).
 * The float solve must find the crossings the double solve finds (the field
 * scales with m, so the double answers are the same at every m). */
static void float_scaling_covers_every_magnitude(void **state)
{
    static const int levels[2] = {ISOCAST_ACCURACY_BALANCED, ISOCAST_ACCURACY_EXACT};
    int e4, lv, k, compared = 0;
    (void)state;
    for (e4 = -560; e4 <= 560; e4++) {
        double m, g[8];
        uint64_t seed = 7;
        if (e4 > -320 && e4 < 320) continue;
        m = pow(2.0, e4 / 8.0);
        g[0] = -m; g[7] = -m; g[1] = m; g[2] = m; g[4] = m; g[3] = g[5] = g[6] = 0.0;
        for (lv = 0; lv < 2; lv++)
            for (k = 0; k < 300; k++) {
                isocast__solver sf, sd;
                isocast__cell_hit hf, hd;
                double a[3], e[3];
                int i, ref, got_f, got_d;
                if (k < 64) {                        /* corner to corner: the diagonal has B = -18 m */
                    for (i = 0; i < 3; i++) { a[i] = (k >> i) & 1; e[i] = (k >> (3 + i)) & 1; }
                    if (k % 9 == 0 || g[k & 7] == 0.0) continue;   /* a == e, or a start on the surface */
                } else {
                    for (i = 0; i < 3; i++) { a[i] = tu_uniform(&seed); e[i] = tu_uniform(&seed); }
                    a[k % 3] = 0.0;                  /* enter through a face */
                    e[(k + 1) % 3] = 1.0;            /* leave through another */
                }
                isocast__solver_for_level(&sd, levels[lv]);
                sd.precision = ISOCAST_PRECISION_DOUBLE;
                sf = sd;
                sf.precision = ISOCAST_PRECISION_FLOAT;
                ref = isocast__class_at(g, a, &sd);
                assert_int_equal(isocast__class_at(g, a, &sf), ref);
                got_d = isocast__intersect_cell(g, a, e, ref, &sd, &hd);
                got_f = isocast__intersect_cell(g, a, e, ref, &sf, &hf);
                if (got_d && hd.touch) continue;     /* a tangency: resolvable to sqrt(eps) only */
                if (got_f != got_d)
                    fail_msg("m = %g, level %d, segment %d: float %s, double %s (s = %g)", m, levels[lv], k,
                             got_f ? "hit" : "miss", got_d ? "hit" : "miss", got_d ? hd.s : hf.s);
                if (got_d && fabs(hf.s - hd.s) > 1e-3)
                    fail_msg("m = %g, level %d: float s = %.9g, double %.9g", m, levels[lv], hf.s, hd.s);
                compared++;
            }
    }
    assert_true(compared > 80000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(trilinear_field_matches_closed_form),
        cmocka_unit_test(plane_and_start_class),
        cmocka_unit_test(start_on_the_surface),
        cmocka_unit_test(float_underflow_keeps_the_class),
        cmocka_unit_test(float_scaling_covers_every_magnitude),
    };
    return cmocka_run_group_tests_name("intersect", tests, NULL, NULL);
}
