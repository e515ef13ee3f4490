/* test_synth.c - isocast_volume_generate: the fields, their integer mapping,
 * determinism, thread independence and the error paths. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#  define M_PI 3.14159265358979323846
#endif

static isocast_volume *gen(isocast_generator g, uint32_t nx, uint32_t ny, uint32_t nz,
                           isocast_scalar_type type, uint32_t threads)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    d.generator = g;
    d.dims[0] = nx; d.dims[1] = ny; d.dims[2] = nz;
    d.type = type;
    d.num_threads = threads;
    assert_ok(isocast_volume_generate(&v, &d));
    assert_non_null(v);
    return v;
}

static double val(const isocast_volume *v, uint32_t x, uint32_t y, uint32_t z)
{
    double f = NAN;
    assert_ok(isocast_volume_get_value(v, x, y, z, &f));
    return f;
}

static isocast_volume_info info_of(const isocast_volume *v)
{
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    assert_ok(isocast_volume_get_info(v, &info));
    return info;
}

/* All samples, x fastest (caller frees). */
static double *all_samples(const isocast_volume *v)
{
    isocast_volume_info info = info_of(v);
    size_t n = (size_t)info.dims[0] * info.dims[1] * info.dims[2], i = 0;
    double *s = (double *)malloc(n * sizeof *s);
    uint32_t x, y, z;
    assert_non_null(s);
    for (z = 0; z < info.dims[2]; z++)
        for (y = 0; y < info.dims[1]; y++)
            for (x = 0; x < info.dims[0]; x++) s[i++] = val(v, x, y, z);
    return s;
}

static void assert_same_samples(const isocast_volume *a, const isocast_volume *b)
{
    isocast_volume_info ia = info_of(a), ib = info_of(b);
    size_t n, i;
    double *sa, *sb;
    assert_memory_equal(ia.dims, ib.dims, sizeof ia.dims);
    assert_int_equal(ia.type, ib.type);
    n = (size_t)ia.dims[0] * ia.dims[1] * ia.dims[2];
    sa = all_samples(a);
    sb = all_samples(b);
    for (i = 0; i < n; i++)
        if (memcmp(&sa[i], &sb[i], sizeof sa[i]) != 0)
            fail_msg("sample %zu differs: %.17g vs %.17g", i, sa[i], sb[i]);
    free(sa);
    free(sb);
}

/* ---- Marschner-Lobb, computed here from the published formula -------------- */
static double ml_ref(uint32_t i, uint32_t j, uint32_t k, uint32_t n, double fm, double alpha)
{
    double x = -1.0 + 2.0 * i / (n - 1.0), y = -1.0 + 2.0 * j / (n - 1.0);
    double z = -1.0 + 2.0 * k / (n - 1.0);
    double r = sqrt(x * x + y * y);
    double rho = cos(2.0 * M_PI * fm * cos(M_PI * r / 2.0));
    return (1.0 - sin(M_PI * z / 2.0) + alpha * (1.0 + rho)) / (2.0 * (1.0 + alpha));
}

static const uint32_t ml_points[][3] = {
    {20, 20, 20}, {0, 0, 0}, {40, 40, 40}, {3, 17, 29}, {40, 0, 11}, {20, 20, 0}, {20, 20, 40},
    {31, 8, 20}, {25, 20, 20}, {10, 33, 5}};

static void test_ml_f32(void **state)
{
    isocast_volume *v = gen(ISOCAST_GEN_MARSCHNER_LOBB, 41, 41, 41, 0, 0);
    isocast_volume_info info = info_of(v);
    size_t i;
    double *s;
    (void)state;
    assert_int_equal(info.type, ISOCAST_SCALAR_F32);
    assert_int_equal(info.dims[0], 41);
    assert_true(info.spacing.x == 1.0f && info.spacing.y == 1.0f && info.spacing.z == 1.0f);
    assert_true(info.origin.x == 0.0f && info.origin.y == 0.0f && info.origin.z == 0.0f);
    assert_true(info.suggested_isovalue == 0.5);
    /* the centre: (1 - 0 + 0.25 (1 + cos 12 pi)) / 2.5 */
    assert_true(fabs(val(v, 20, 20, 20) - 0.6) < 1e-6);
    for (i = 0; i < sizeof ml_points / sizeof ml_points[0]; i++) {
        const uint32_t *p = ml_points[i];
        double want = ml_ref(p[0], p[1], p[2], 41, 6.0, 0.25);
        double got = val(v, p[0], p[1], p[2]);
        if (fabs(got - want) > 1e-6)
            fail_msg("ML(%u,%u,%u) = %.9g, formula %.9g", p[0], p[1], p[2], got, want);
    }
    /* The known wrong variants differ from the standard form here. */
    {
        double got = val(v, 20, 20, 10);          /* z = -0.5: sin flips if the sign is wrong */
        double flipped = (1.0 + sin(M_PI * -0.5 / 2.0) + 0.25 * 2.0) / 2.5;
        assert_true(fabs(got - ml_ref(20, 20, 10, 41, 6.0, 0.25)) < 1e-6);
        assert_true(fabs(got - flipped) > 0.1);
    }
    s = all_samples(v);
    for (i = 0; i < 41u * 41u * 41u; i++) assert_true(s[i] >= 0.0 && s[i] <= 1.0);
    free(s);
    assert_true(info.value_min >= 0.0 && info.value_max <= 1.0);
    assert_true(info.value_max - info.value_min > 0.9);
    isocast_volume_release(v);
}

static void test_ml_params_and_f64(void **state)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    size_t i;
    (void)state;
    d.generator = ISOCAST_GEN_MARSCHNER_LOBB;
    d.dims[0] = d.dims[1] = d.dims[2] = 41;
    d.type = ISOCAST_SCALAR_F64;
    d.params[0] = 3.0;
    d.params[1] = 0.5;
    assert_ok(isocast_volume_generate(&v, &d));
    assert_int_equal(info_of(v).type, ISOCAST_SCALAR_F64);
    for (i = 0; i < sizeof ml_points / sizeof ml_points[0]; i++) {
        const uint32_t *p = ml_points[i];
        assert_true(fabs(val(v, p[0], p[1], p[2]) - ml_ref(p[0], p[1], p[2], 41, 3.0, 0.5)) < 1e-12);
    }
    isocast_volume_release(v);
}

static void test_ml_integer_types(void **state)
{
    isocast_volume *u16 = gen(ISOCAST_GEN_MARSCHNER_LOBB, 41, 41, 41, ISOCAST_SCALAR_U16, 0);
    isocast_volume *i16 = gen(ISOCAST_GEN_MARSCHNER_LOBB, 41, 41, 41, ISOCAST_SCALAR_I16, 0);
    isocast_volume *u8 = gen(ISOCAST_GEN_MARSCHNER_LOBB, 41, 41, 41, ISOCAST_SCALAR_U8, 0);
    size_t i;
    (void)state;
    assert_int_equal(info_of(u16).type, ISOCAST_SCALAR_U16);
    assert_true(info_of(u16).suggested_isovalue == 0.5 * 65535.0);
    assert_true(info_of(i16).suggested_isovalue == 0.5 * 65535.0 - 32768.0);
    assert_true(info_of(u8).suggested_isovalue == 127.5);
    for (i = 0; i < sizeof ml_points / sizeof ml_points[0]; i++) {
        const uint32_t *p = ml_points[i];
        double f = ml_ref(p[0], p[1], p[2], 41, 6.0, 0.25);
        double got = val(u16, p[0], p[1], p[2]);
        if (got != round(f * 65535.0))
            fail_msg("U16 ML(%u,%u,%u) = %g, want round(%.9g * 65535) = %g", p[0], p[1], p[2],
                     got, f, round(f * 65535.0));
        assert_true(val(i16, p[0], p[1], p[2]) == round(f * 65535.0) - 32768.0);
        assert_true(val(u8, p[0], p[1], p[2]) == round(f * 255.0));
    }
    assert_true(val(u16, 20, 20, 20) == round(0.6 * 65535.0));
    isocast_volume_release(u16);
    isocast_volume_release(i16);
    isocast_volume_release(u8);
}

/* ---- spheres and the torus ------------------------------------------------------ */
static void test_sphere(void **state)
{
    /* 41 x 33 x 25: centre (20, 16, 12), R = 0.7 * (25 - 1) / 2 = 8.4 */
    isocast_volume *v = gen(ISOCAST_GEN_SPHERE, 41, 33, 25, 0, 0);
    isocast_volume_info info = info_of(v);
    (void)state;
    assert_int_equal(info.type, ISOCAST_SCALAR_F32);
    assert_true(info.suggested_isovalue == 0.0);
    assert_true(fabs(val(v, 20, 16, 12) - 8.4) < 1e-5);
    assert_true(val(v, 0, 0, 0) < 0.0);
    assert_true(val(v, 40, 32, 24) < 0.0);
    assert_true(fabs(val(v, 0, 0, 0) - (8.4 - sqrt(400.0 + 256.0 + 144.0))) < 1e-5);
    assert_true(val(v, 28, 16, 12) > 0.0);          /* 8 < R */
    assert_true(val(v, 29, 16, 12) < 0.0);          /* 9 > R */
    assert_true(fabs(val(v, 23, 20, 12) - (8.4 - 5.0)) < 1e-5);
    assert_true(fabs(info.value_max - 8.4) < 1e-5);
    isocast_volume_release(v);

    /* U8: the natural range is [-D, D] with D half the diagonal; iso 0 -> 127.5 */
    v = gen(ISOCAST_GEN_SPHERE, 33, 33, 33, ISOCAST_SCALAR_U8, 0);
    info = info_of(v);
    assert_true(info.suggested_isovalue == 127.5);
    assert_true(val(v, 16, 16, 16) > 127.5);
    assert_true(val(v, 0, 0, 0) < 127.5);
    {
        double D = 16.0 * sqrt(3.0), R = 0.7 * 16.0;
        assert_true(val(v, 16, 16, 16) == round((R + D) / (2.0 * D) * 255.0));
        assert_true(val(v, 0, 0, 0) == round((R - D + D) / (2.0 * D) * 255.0));
    }
    isocast_volume_release(v);
}

static void test_torus(void **state)
{
    /* 65^3: c = 32, major 0.5 * 32 = 16, minor 0.15 * 32 = 4.8 */
    isocast_volume *v = gen(ISOCAST_GEN_TORUS, 65, 65, 65, 0, 0);
    int k;
    (void)state;
    assert_true(info_of(v).suggested_isovalue == 0.0);
    assert_true(fabs(val(v, 48, 32, 32) - 4.8) < 1e-5);   /* on the core circle */
    assert_true(fabs(val(v, 32, 16, 32) - 4.8) < 1e-5);
    assert_true(val(v, 32, 32, 32) < 0.0);                 /* the hole */
    assert_true(fabs(val(v, 32, 32, 32) - (4.8 - 16.0)) < 1e-5);
    assert_true(val(v, 48, 32, 40) < 0.0);                 /* 8 above the core */
    assert_true(val(v, 48, 32, 36) > 0.0);                 /* 4 above the core */
    for (k = 0; k < 16; k++) {                             /* around the core circle */
        double a = 2.0 * M_PI * k / 16.0;
        uint32_t x = (uint32_t)lround(32.0 + 16.0 * cos(a)), y = (uint32_t)lround(32.0 + 16.0 * sin(a));
        assert_true(val(v, x, y, 32) > 0.0);
    }
    assert_true(val(v, 0, 0, 0) < 0.0);
    isocast_volume_release(v);
}

static void test_nested_spheres(void **state)
{
    isocast_volume *v = gen(ISOCAST_GEN_NESTED_SPHERES, 33, 33, 33, 0, 0);
    uint32_t k;
    (void)state;
    assert_true(info_of(v).suggested_isovalue == 0.5);
    assert_true(fabs(val(v, 16, 16, 16) - 1.0) < 1e-7);
    for (k = 0; k <= 16; k++) {
        assert_true(fabs(val(v, 16 + k, 16, 16) - (1.0 - k / 16.0)) < 1e-6);
        assert_true(fabs(val(v, 16, 16 - k, 16) - (1.0 - k / 16.0)) < 1e-6);
    }
    assert_true(fabs(val(v, 19, 20, 16) - 0.6875) < 1e-6);    /* distance 5 */
    isocast_volume_release(v);
    v = gen(ISOCAST_GEN_NESTED_SPHERES, 33, 33, 33, ISOCAST_SCALAR_U16, 0);
    assert_true(info_of(v).suggested_isovalue == 0.75 * 65535.0);
    assert_true(val(v, 16, 16, 16) == 65535.0);
    assert_true(val(v, 24, 16, 16) == round(0.75 * 65535.0));
    isocast_volume_release(v);
}

/* ---- turbulence ------------------------------------------------------------------ */
static isocast_volume *turb(uint32_t n, uint64_t seed, uint32_t threads)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    d.generator = ISOCAST_GEN_TURBULENCE;
    d.dims[0] = d.dims[1] = d.dims[2] = n;
    d.seed = seed;
    d.num_threads = threads;
    assert_ok(isocast_volume_generate(&v, &d));
    return v;
}

static void test_turbulence_basics(void **state)
{
    isocast_volume *a = turb(64, 7, 0), *b = turb(64, 7, 2), *c = turb(64, 8, 0);
    isocast_volume_info info = info_of(a);
    double *sa, *sc;
    size_t n = 64u * 64u * 64u, i, differ = 0, inside = 0, bottom_in = 0, top_in = 0;
    (void)state;
    assert_int_equal(info.type, ISOCAST_SCALAR_U8);
    assert_true(info.suggested_isovalue == 127.5);
    assert_true(info.value_min == 0.0 && info.value_max == 255.0);
    assert_same_samples(a, b);
    sa = all_samples(a);
    sc = all_samples(c);
    for (i = 0; i < n; i++) {
        differ += sa[i] != sc[i];
        inside += sa[i] >= info.suggested_isovalue;
    }
    for (i = 0; i < 64u * 64u; i++) {
        bottom_in += sa[i] >= 127.5;
        top_in += sa[n - 1 - i] >= 127.5;
    }
    assert_true(differ > n / 10);                       /* another seed, another field */
    assert_true(inside > n / 4 && inside < 3 * n / 4);  /* both classes, about half each */
    assert_true(bottom_in == 0);                        /* light fluid below */
    assert_true(top_in == 64u * 64u);                   /* heavy fluid above */
    free(sa);
    free(sc);
    isocast_volume_release(a);
    isocast_volume_release(b);
    isocast_volume_release(c);
}

/* Depth complexity: sign changes of (f - iso) along every z column. */
static double mean_z_crossings(const isocast_volume *v, double iso)
{
    isocast_volume_info info = info_of(v);
    uint32_t nx = info.dims[0], ny = info.dims[1], nz = info.dims[2], x, y, z;
    double *s = all_samples(v);
    uint64_t total = 0;
    for (y = 0; y < ny; y++)
        for (x = 0; x < nx; x++) {
            int prev = s[x + (size_t)nx * y] >= iso;
            for (z = 1; z < nz; z++) {
                int cur = s[x + (size_t)nx * (y + (size_t)ny * z)] >= iso;
                total += cur != prev;
                prev = cur;
            }
        }
    free(s);
    return (double)total / ((double)nx * ny);
}

static void test_turbulence_depth_complexity(void **state)
{
    isocast_volume *v = turb(128, 1, 0);
    double m = mean_z_crossings(v, info_of(v).suggested_isovalue);
    (void)state;
    print_message("# turbulence 128^3: %.2f crossings per z column\n", m);
    assert_true(m >= 6.0);
    isocast_volume_release(v);
    v = turb(96, 12345, 0);
    m = mean_z_crossings(v, info_of(v).suggested_isovalue);
    print_message("# turbulence 96^3: %.2f crossings per z column\n", m);
    assert_true(m >= 6.0);
    isocast_volume_release(v);
}

static void test_turbulence_params(void **state)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL, *w = NULL;
    (void)state;
    d.generator = ISOCAST_GEN_TURBULENCE;
    d.dims[0] = d.dims[1] = d.dims[2] = 48;
    d.type = ISOCAST_SCALAR_F32;
    assert_ok(isocast_volume_generate(&v, &d));
    assert_true(info_of(v).suggested_isovalue == 0.5);
    assert_true(info_of(v).value_min >= 0.0 && info_of(v).value_max <= 1.0);
    d.params[0] = 0.4;            /* the default, spelled out */
    d.params[1] = 1.0;
    assert_ok(isocast_volume_generate(&w, &d));
    assert_same_samples(v, w);
    isocast_volume_release(w);
    d.params[1] = 2.0;            /* finer features: a different field */
    assert_ok(isocast_volume_generate(&w, &d));
    assert_true(val(v, 10, 20, 24) != val(w, 10, 20, 24) || val(v, 30, 5, 22) != val(w, 30, 5, 22));
    isocast_volume_release(w);
    isocast_volume_release(v);
}

/* ---- thread independence and defaults ------------------------------------------- */
/* The head phantom: air outside the head, the brain at the centre, the skull
 * along the top of the head above it, bone values at most about 2100, and the
 * same bytes for a float volume (rounded) and any thread count. */
static void test_head_phantom(void **state)
{
    isocast_volume *v = gen(ISOCAST_GEN_HEAD_PHANTOM, 49, 49, 49, 0, 1);
    isocast_volume *w = gen(ISOCAST_GEN_HEAD_PHANTOM, 49, 49, 49, 0, 2);
    isocast_volume *f = gen(ISOCAST_GEN_HEAD_PHANTOM, 49, 49, 49, ISOCAST_SCALAR_F32, 2);
    isocast_volume_info info = info_of(v);
    uint32_t z, top_bone = 0, x, y;
    (void)state;
    assert_int_equal(info.type, ISOCAST_SCALAR_U16);           /* the natural type */
    assert_true(info.suggested_isovalue == 500.0);
    assert_true(val(v, 0, 0, 0) == 0.0 && val(v, 48, 48, 48) == 0.0);   /* corners: air */
    /* off the midline fissure (CSF, about 900 at x = 0), the brain: 1150 +- 90 */
    assert_in_range((long)val(v, 24, 24, 24), 800, 1000);
    assert_in_range((long)val(v, 20, 24, 24), 1050, 1250);
    /* straight up from there: brain, then the skull (> 1500), then air */
    for (z = 24; z < 49; z++)
        if (val(v, 20, 24, z) > 1500.0) top_bone = z;
    assert_in_range(top_bone, 40, 46);
    assert_true(val(v, 20, 24, 48) < 500.0);
    assert_true(info.value_max > 1800.0 && info.value_max < 2300.0);
    assert_same_samples(v, w);
    for (z = 0; z < 49; z += 3)
        for (y = 0; y < 49; y += 2)
            for (x = 0; x < 49; x++)
                assert_true(fabs(floor(val(f, x, y, z) + 0.5) - val(v, x, y, z)) == 0.0);
    isocast_volume_release(v);
    isocast_volume_release(w);
    isocast_volume_release(f);
}

static void test_threads_do_not_matter(void **state)
{
    static const isocast_generator gens[] = {ISOCAST_GEN_MARSCHNER_LOBB, ISOCAST_GEN_SPHERE,
                                             ISOCAST_GEN_TORUS, ISOCAST_GEN_NESTED_SPHERES,
                                             ISOCAST_GEN_TURBULENCE};
    size_t g;
    (void)state;
    for (g = 0; g < sizeof gens / sizeof gens[0]; g++) {
        isocast_volume *a = gen(gens[g], 37, 29, 23, 0, 1);
        isocast_volume *b = gen(gens[g], 37, 29, 23, 0, 3);
        isocast_volume *c = gen(gens[g], 37, 29, 23, ISOCAST_SCALAR_U16, 1);
        isocast_volume *e = gen(gens[g], 37, 29, 23, ISOCAST_SCALAR_U16, 3);
        assert_same_samples(a, b);
        assert_same_samples(c, e);
        assert_true(info_of(a).suggested_isovalue == info_of(b).suggested_isovalue);
        isocast_volume_release(a);
        isocast_volume_release(b);
        isocast_volume_release(c);
        isocast_volume_release(e);
    }
}

static void test_defaults_and_small(void **state)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    isocast_volume_info info;
    (void)state;
    d.generator = ISOCAST_GEN_SPHERE;
    d.dims[1] = 10;
    assert_ok(isocast_volume_generate(&v, &d));
    info = info_of(v);
    assert_int_equal(info.dims[0], 64);
    assert_int_equal(info.dims[1], 10);
    assert_int_equal(info.dims[2], 64);
    isocast_volume_release(v);
    /* one sample: every generator stays finite */
    {
        static const isocast_generator gens[] = {ISOCAST_GEN_MARSCHNER_LOBB, ISOCAST_GEN_SPHERE,
                                                 ISOCAST_GEN_TORUS, ISOCAST_GEN_NESTED_SPHERES,
                                                 ISOCAST_GEN_TURBULENCE};
        size_t g;
        for (g = 0; g < sizeof gens / sizeof gens[0]; g++) {
            v = gen(gens[g], 1, 1, 1, ISOCAST_SCALAR_F32, 0);
            assert_true(isfinite(val(v, 0, 0, 0)));
            assert_int_equal(info_of(v).nonfinite_count, 0);
            isocast_volume_release(v);
            v = gen(gens[g], 5, 1, 3, ISOCAST_SCALAR_F32, 4);
            assert_int_equal(info_of(v).nonfinite_count, 0);
            isocast_volume_release(v);
        }
    }
}

/* ---- errors -------------------------------------------------------------------------- */
static void expect_fail(const isocast_generator_desc *d, isocast_status want)
{
    isocast_volume *v = (isocast_volume *)(uintptr_t)1;   /* must be reset to NULL */
    isocast_status st = isocast_volume_generate(&v, d);
    if (st != want)
        fail_msg("got %s (%s), want %s", isocast_status_name(st), isocast_last_error_message(),
                 isocast_status_name(want));
    assert_null(v);
    assert_true(strlen(isocast_last_error_message()) > 0);
}

static void test_errors(void **state)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT, e;
    isocast_volume *v = (isocast_volume *)(uintptr_t)1;
    (void)state;
    d.generator = ISOCAST_GEN_SPHERE;
    d.dims[0] = d.dims[1] = d.dims[2] = 8;

    assert_int_equal(isocast_volume_generate(NULL, &d), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_int_equal(isocast_volume_generate(&v, NULL), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_null(v);

    e = d; e.size = 8;                         expect_fail(&e, ISOCAST_ERR_ABI_MISMATCH);
    e = d; e.size = 0;                         expect_fail(&e, ISOCAST_ERR_ABI_MISMATCH);
    e = d; e.size = offsetof(isocast_generator_desc, reserved32) - 8; expect_fail(&e, ISOCAST_ERR_ABI_MISMATCH);
    e = d; e.generator = (isocast_generator)0;  expect_fail(&e, ISOCAST_ERR_UNSUPPORTED);
    e = d; e.generator = (isocast_generator)99; expect_fail(&e, ISOCAST_ERR_UNSUPPORTED);
    e = d; e.type = (isocast_scalar_type)17;   expect_fail(&e, ISOCAST_ERR_UNSUPPORTED);
    e = d; e.reserved32 = 1;                   expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);
    e = d; e.reserved[0] = 1;                  expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);
    e = d; e.reserved[2] = 1;                  expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);
    e = d; e.dims[1] = 70000;                  expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);
    e = d; e.dims[0] = e.dims[1] = e.dims[2] = 65535; expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);
    e = d; e.params[0] = -1.0;                 expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);
    e = d; e.params[0] = NAN;                  expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);
    e = d; e.params[0] = INFINITY;             expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);
    e = d; e.params[1] = 0.5;                  expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT); /* unused */
    e = d; e.generator = ISOCAST_GEN_NESTED_SPHERES; e.params[0] = 1.0;
    expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);
    e = d; e.generator = ISOCAST_GEN_TURBULENCE; e.params[1] = 1e9;
    expect_fail(&e, ISOCAST_ERR_INVALID_ARGUMENT);

    /* A newer caller: a larger struct whose extra bytes are zero is fine,
     * a non-zero extra byte is not. */
    {
        struct { isocast_generator_desc d; uint64_t extra[2]; } big;
        memset(&big, 0, sizeof big);
        big.d = d;
        big.d.size = sizeof big;
        v = NULL;
        assert_ok(isocast_volume_generate(&v, &big.d));
        assert_non_null(v);
        isocast_volume_release(v);
        big.extra[1] = 5;
        expect_fail(&big.d, ISOCAST_ERR_ABI_MISMATCH);
    }
}


/* The value range a generated volume reports is that of its samples. */
static void test_range_matches_samples(void **state)
{
    static const isocast_generator gens[] = {ISOCAST_GEN_MARSCHNER_LOBB, ISOCAST_GEN_SPHERE, ISOCAST_GEN_TORUS,
                                             ISOCAST_GEN_NESTED_SPHERES, ISOCAST_GEN_TURBULENCE,
                                             ISOCAST_GEN_HEAD_PHANTOM};
    static const isocast_scalar_type types[] = {ISOCAST_SCALAR_U8, ISOCAST_SCALAR_U16, ISOCAST_SCALAR_I16,
                                                ISOCAST_SCALAR_F32, ISOCAST_SCALAR_F64};
    size_t g, t, i;
    (void)state;
    for (g = 0; g < sizeof gens / sizeof gens[0]; g++)
        for (t = 0; t < sizeof types / sizeof types[0]; t++) {
            isocast_volume *v = gen(gens[g], 23, 17, 29, types[t], (uint32_t)(t % 3));
            isocast_volume_info info = info_of(v);
            size_t n = 23u * 17u * 29u;
            double *sm = all_samples(v), lo = INFINITY, hi = -INFINITY;
            for (i = 0; i < n; i++) {
                if (sm[i] < lo) lo = sm[i];
                if (sm[i] > hi) hi = sm[i];
            }
            if (info.value_min != lo || info.value_max != hi)
                fail_msg("generator %d type %d: range %.17g..%.17g, samples %.17g..%.17g", (int)gens[g],
                         (int)types[t], info.value_min, info.value_max, lo, hi);
            assert_int_equal(info.nonfinite_count, 0);
            free(sm);
            isocast_volume_release(v);
        }
}

/* ---- parameter ranges ----------------------------------------------------------------
 * Every parameter is 0 (its default) or within its documented range; just
 * outside is INVALID_ARGUMENT with a message, and the range's ends give a
 * finite volume in every type. */
typedef struct { isocast_generator gen; int index; double min, max; } param_range;

static const param_range ranges[] = {
    {ISOCAST_GEN_MARSCHNER_LOBB, 0, 1e-6, 1e4}, {ISOCAST_GEN_MARSCHNER_LOBB, 1, 1e-6, 1e6},
    {ISOCAST_GEN_SPHERE, 0, 1e-6, 1e3},         {ISOCAST_GEN_TORUS, 0, 1e-6, 1e3},
    {ISOCAST_GEN_TORUS, 1, 1e-6, 1e3},          {ISOCAST_GEN_TURBULENCE, 0, 1e-6, 10.0},
    {ISOCAST_GEN_TURBULENCE, 1, 1e-6, 1e3}};

static void assert_all_finite(const isocast_volume *v)
{
    isocast_volume_info info = info_of(v);
    size_t n = (size_t)info.dims[0] * info.dims[1] * info.dims[2], i;
    double *s = all_samples(v);
    assert_int_equal(info.nonfinite_count, 0);
    assert_true(isfinite(info.value_min) && isfinite(info.value_max));
    assert_true(isfinite(info.suggested_isovalue));
    for (i = 0; i < n; i++)
        if (!isfinite(s[i])) fail_msg("sample %zu is %g", i, s[i]);
    free(s);
}

static void test_param_ranges(void **state)
{
    static const isocast_scalar_type types[] = {ISOCAST_SCALAR_U8, ISOCAST_SCALAR_I16, ISOCAST_SCALAR_F32,
                                                ISOCAST_SCALAR_F64};
    size_t r, t;
    (void)state;
    for (r = 0; r < sizeof ranges / sizeof ranges[0]; r++) {
        const param_range *p = &ranges[r];
        const double bad[] = {nextafter(p->min, 0.0), nextafter(p->max, INFINITY), -p->min, 4.4e-310, 1e-300,
                              1e308, -0.5, NAN, INFINITY, -INFINITY};
        const double good[] = {p->min, p->max};
        isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
        size_t i;
        d.generator = p->gen;
        d.dims[0] = 19; d.dims[1] = 11; d.dims[2] = 13;
        d.seed = 3;
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            d.params[p->index] = bad[i];
            expect_fail(&d, ISOCAST_ERR_INVALID_ARGUMENT);
            assert_non_null(strstr(isocast_last_error_message(), "within"));
        }
        for (i = 0; i < sizeof good / sizeof good[0]; i++)
            for (t = 0; t < sizeof types / sizeof types[0]; t++) {
                isocast_volume *v = NULL;
                d.params[p->index] = good[i];
                d.type = types[t];
                assert_ok(isocast_volume_generate(&v, &d));
                assert_all_finite(v);
                isocast_volume_release(v);
            }
    }
}

/* The reproducers of the defect: a denormal layer half-width made 1/w = inf
 * and the samples NaN (cast to uint8_t: undefined behaviour); huge
 * Marschner-Lobb parameters did the same. */
static void test_bad_params_from_reproducers(void **state)
{
    isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
    (void)state;
    d.generator = ISOCAST_GEN_TURBULENCE;
    d.dims[0] = 24; d.dims[1] = 16; d.dims[2] = 8;
    d.num_threads = 1;
    d.params[0] = 4.4e-310;
    expect_fail(&d, ISOCAST_ERR_INVALID_ARGUMENT);            /* u8 */
    d.type = ISOCAST_SCALAR_F32;
    expect_fail(&d, ISOCAST_ERR_INVALID_ARGUMENT);
    d.type = 0;
    d.params[0] = 1e-300;
    expect_fail(&d, ISOCAST_ERR_INVALID_ARGUMENT);
    memset(d.params, 0, sizeof d.params);
    d.generator = ISOCAST_GEN_MARSCHNER_LOBB;
    d.type = ISOCAST_SCALAR_U8;
    d.params[0] = d.params[1] = 1e308;
    expect_fail(&d, ISOCAST_ERR_INVALID_ARGUMENT);
    d.params[0] = 0.0;                                         /* alpha alone */
    expect_fail(&d, ISOCAST_ERR_INVALID_ARGUMENT);
    d.params[0] = 1e308; d.params[1] = 0.0;                    /* fM alone */
    expect_fail(&d, ISOCAST_ERR_INVALID_ARGUMENT);
}

/* ---- the samples do not change ------------------------------------------------------
 * FNV-1a hashes of the samples (as doubles, x fastest) of the turbulence
 * generator's first implementation (one sample at a time), before it was
 * vectorised: the vectorised rows must give the same bytes.  f64 volumes
 * pin the natural values themselves. */
static uint64_t sample_hash(const isocast_volume *v)
{
    isocast_volume_info info = info_of(v);
    size_t n = (size_t)info.dims[0] * info.dims[1] * info.dims[2], i;
    double *s = all_samples(v);
    uint64_t h = 0xcbf29ce484222325ull;
    for (i = 0; i < n; i++) {
        unsigned char b[sizeof(double)];
        size_t k;
        memcpy(b, &s[i], sizeof b);
        for (k = 0; k < sizeof b; k++) { h ^= b[k]; h *= 0x100000001b3ull; }
    }
    free(s);
    return h;
}

typedef struct {
    uint32_t dims[3];
    isocast_scalar_type type;
    uint64_t seed;
    double   p0, p1;
    uint64_t hash;
} golden;

static void test_turbulence_golden(void **state)
{
    static const golden cases[] = {
        {{64, 64, 64}, 0, 7, 0, 0, 0x9c8bdf973bf4c40bull},
        {{64, 64, 64}, ISOCAST_SCALAR_F64, 7, 0, 0, 0x5a36b48b1a530551ull},
        {{1100, 6, 40}, ISOCAST_SCALAR_F64, 5, 0, 0, 0x3b25d15ca781de98ull},      /* 6 octaves, one fading */
        {{1100, 6, 40}, 0, 5, 0, 0, 0xb4d2c9aefa7d7914ull},
        {{97, 61, 43}, ISOCAST_SCALAR_F32, 3, 0.25, 1.7, 0x43670accd2f3ee6bull},
        {{300, 40, 41}, ISOCAST_SCALAR_F64, 123456789, 3, 0.5, 0x28a3a478d740ebb5ull},
        {{37, 29, 23}, ISOCAST_SCALAR_U16, 0, 0, 0, 0x8baf0190fc15425aull},
        {{130, 130, 17}, ISOCAST_SCALAR_F64, 99, 0.05, 2, 0x7382ecdb78951f0dull},
        {{2048, 4, 64}, ISOCAST_SCALAR_F64, 11, 0, 0, 0xcad837c813c65210ull},     /* the 2048 octaves */
        {{200, 30, 30}, ISOCAST_SCALAR_F64, 2, 1e-6, 1000, 0x9dd99004eee70f98ull}, /* range ends */
        {{100, 30, 90}, ISOCAST_SCALAR_F64, 2, 10, 1e-6, 0x15ab6110100e8b26ull},
        {{65, 3, 2}, ISOCAST_SCALAR_F64, 1, 0.01, 37, 0x0fb488377ec45285ull},
        {{5, 1, 3}, ISOCAST_SCALAR_F64, 0, 0, 0, 0x47774debb262dd23ull},
        {{3, 7, 1}, ISOCAST_SCALAR_F64, 0, 0, 0, 0xf918d2b7c5e89fa6ull}};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const golden *g = &cases[i];
        isocast_generator_desc d = ISOCAST_GENERATOR_DESC_INIT;
        isocast_volume *v = NULL;
        uint64_t h;
        d.generator = ISOCAST_GEN_TURBULENCE;
        memcpy(d.dims, g->dims, sizeof d.dims);
        d.type = g->type;
        d.seed = g->seed;
        d.params[0] = g->p0;
        d.params[1] = g->p1;
        d.num_threads = (uint32_t)(i % 3);
        assert_ok(isocast_volume_generate(&v, &d));
        h = sample_hash(v);
        if (h != g->hash)
            fail_msg("turbulence %ux%ux%u type %d seed %llu params %g,%g: hash %016llx, want %016llx", g->dims[0],
                     g->dims[1], g->dims[2], (int)g->type, (unsigned long long)g->seed, g->p0, g->p1,
                     (unsigned long long)h, (unsigned long long)g->hash);
        isocast_volume_release(v);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ml_f32),
        cmocka_unit_test(test_ml_params_and_f64),
        cmocka_unit_test(test_ml_integer_types),
        cmocka_unit_test(test_sphere),
        cmocka_unit_test(test_torus),
        cmocka_unit_test(test_nested_spheres),
        cmocka_unit_test(test_turbulence_basics),
        cmocka_unit_test(test_turbulence_depth_complexity),
        cmocka_unit_test(test_turbulence_params),
        cmocka_unit_test(test_head_phantom),
        cmocka_unit_test(test_threads_do_not_matter),
        cmocka_unit_test(test_defaults_and_small),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_range_matches_samples),
        cmocka_unit_test(test_param_ranges),
        cmocka_unit_test(test_bad_params_from_reproducers),
        cmocka_unit_test(test_turbulence_golden),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
