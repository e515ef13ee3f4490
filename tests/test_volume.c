/* test_volume.c - black-box tests of volumes and the small global functions:
 * isocast_volume_create for every scalar type (copied and borrowed), the
 * borrowed-data release contract, every descriptor error, get_info and
 * get_value, status names, scalar sizes and the version.
 *
 * Every failing call is checked for three things: the status, *out == NULL,
 * and a fresh thread-local message.  "Fresh" is checked by priming the
 * message with a different, known failure first (prime_message()), so a
 * failure that forgets to set the message is caught even though the buffer
 * is never cleared. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const isocast_scalar_type all_types[] = {
    ISOCAST_SCALAR_U8, ISOCAST_SCALAR_U16, ISOCAST_SCALAR_I16, ISOCAST_SCALAR_F32, ISOCAST_SCALAR_F64,
};
#define NUM_TYPES (sizeof all_types / sizeof all_types[0])

/* ---- helpers ------------------------------------------------------------------ */

static char g_primed[256];

/* Sets this thread's message to a known text that no check below produces:
 * the failure of get_value at (4242,4343,4444) on a 1x1x1 volume. */
static void prime_message(void)
{
    static const float one = 1.0f;
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *v = NULL;
    double got = 0.0;
    d.dims[0] = d.dims[1] = d.dims[2] = 1;
    d.type = ISOCAST_SCALAR_F32;
    d.data = &one;
    d.data_size = sizeof one;
    assert_int_equal(isocast_volume_create(&v, &d), ISOCAST_OK);
    assert_int_equal(isocast_volume_get_value(v, 4242, 4343, 4444, &got), ISOCAST_ERR_INVALID_ARGUMENT);
    isocast_volume_release(v);
    snprintf(g_primed, sizeof g_primed, "%s", isocast_last_error_message());
    assert_true(strstr(g_primed, "4242") != NULL);
}

/* The last failure set a message of its own (not empty, not the primer). */
static void assert_fresh_message(void)
{
    const char *m = isocast_last_error_message();
    assert_non_null(m);
    if (m[0] == '\0' || strcmp(m, g_primed) == 0)
        fail_msg("the failing call left no message of its own (message: \"%s\")", m);
}

/* Creates from d and expects failure `want`, *out cleared, a fresh message. */
static void expect_create_fails(const isocast_volume_desc *d, isocast_status want)
{
    isocast_volume *v = (isocast_volume *)(uintptr_t)0x1;    /* garbage on purpose */
    isocast_status st;
    prime_message();
    st = isocast_volume_create(&v, d);
    if (st != want)
        fail_msg("isocast_volume_create -> %s, expected %s (%s)", isocast_status_name(st),
                 isocast_status_name(want), isocast_last_error_message());
    assert_null(v);
    assert_fresh_message();
}

/* Deterministic values spanning each type's range; exactly representable. */
static double sample_value(isocast_scalar_type t, uint32_t i)
{
    uint32_t h = (i + 1u) * 2654435761u;
    switch (t) {
    case ISOCAST_SCALAR_U8:  return (double)(h >> 24);
    case ISOCAST_SCALAR_U16: return (double)(h >> 16);
    case ISOCAST_SCALAR_I16: return (double)((int32_t)(h >> 16) - 32768);
    case ISOCAST_SCALAR_F32: return (double)(float)(sin(i * 0.7) * 1000.0 + i * 0.125);
    default:                 return sin(i * 0.37) * 1e6 + i / 3.0;
    }
}

static void store(void *buf, isocast_scalar_type t, size_t i, double v)
{
    switch (t) {
    case ISOCAST_SCALAR_U8:  ((uint8_t *)buf)[i] = (uint8_t)v; break;
    case ISOCAST_SCALAR_U16: ((uint16_t *)buf)[i] = (uint16_t)v; break;
    case ISOCAST_SCALAR_I16: ((int16_t *)buf)[i] = (int16_t)v; break;
    case ISOCAST_SCALAR_F32: ((float *)buf)[i] = (float)v; break;
    default:                 ((double *)buf)[i] = v; break;
    }
}

/* n samples of type t from sample_value(). */
static void *make_data(isocast_scalar_type t, size_t n)
{
    void *buf = malloc(n * isocast_scalar_size(t) + 1);
    size_t i;
    assert_non_null(buf);
    for (i = 0; i < n; i++) store(buf, t, i, sample_value(t, (uint32_t)i));
    return buf;
}

/* A valid desc for a 2x2x2 F32 volume over `data` (8 floats). */
static isocast_volume_desc small_desc(const float *data)
{
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    d.dims[0] = d.dims[1] = d.dims[2] = 2;
    d.type = ISOCAST_SCALAR_F32;
    d.data = data;
    d.data_size = 8 * sizeof(float);
    return d;
}

/* Release tracking for borrowed data. */
typedef struct release_tracker {
    int calls;
    const void *last_data;
    void *last_user;
} release_tracker;

static void on_release(void *user_data, const void *data)
{
    release_tracker *t = (release_tracker *)user_data;
    t->calls++;
    t->last_data = data;
    t->last_user = user_data;
}

/* Checks info and every sample of a volume created from make_data(t, ...). */
static void check_volume(const isocast_volume *v, isocast_scalar_type t, const uint32_t dims[3],
                         const isocast_vec3f *spacing, const isocast_vec3f *origin, uint32_t borrowed)
{
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    double lo = INFINITY, hi = -INFINITY;
    uint32_t x, y, z, i = 0;
    assert_ok(isocast_volume_get_info(v, &info));
    assert_int_equal(info.size, sizeof info);
    assert_int_equal(info.dims[0], dims[0]);
    assert_int_equal(info.dims[1], dims[1]);
    assert_int_equal(info.dims[2], dims[2]);
    assert_int_equal(info.type, t);
    assert_true(info.spacing.x == spacing->x && info.spacing.y == spacing->y && info.spacing.z == spacing->z);
    assert_true(info.origin.x == origin->x && info.origin.y == origin->y && info.origin.z == origin->z);
    assert_int_equal(info.borrowed, borrowed);
    assert_int_equal(info.nonfinite_count, 0);
    assert_true(isnan(info.suggested_isovalue));   /* not a generator volume */
    assert_true(info.sample_bytes >= (uint64_t)dims[0] * dims[1] * dims[2] * isocast_scalar_size(t));
    for (z = 0; z < dims[2]; z++)
        for (y = 0; y < dims[1]; y++)
            for (x = 0; x < dims[0]; x++, i++) {
                double want = sample_value(t, i), got = -12345.0;
                assert_ok(isocast_volume_get_value(v, x, y, z, &got));
                if (got != want)
                    fail_msg("type %d sample (%u,%u,%u): got %.17g, want %.17g", (int)t, x, y, z, got, want);
                if (want < lo) lo = want;
                if (want > hi) hi = want;
            }
    assert_true(info.value_min == lo);
    assert_true(info.value_max == hi);
}

/* ---- creation, every type ------------------------------------------------------- */

static void create_copied_every_type(void **state)
{
    /* 5x3x2: not a multiple of the library's 4^3 bricks on any axis. */
    const uint32_t dims[3] = {5, 3, 2};
    const isocast_vec3f spacing = {0.5f, 2.0f, 1.25f}, origin = {-1.0f, 3.5f, 100.0f};
    size_t k, n = 5 * 3 * 2;
    (void)state;
    for (k = 0; k < NUM_TYPES; k++) {
        isocast_scalar_type t = all_types[k];
        isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
        isocast_volume *v = NULL;
        size_t bytes = n * isocast_scalar_size(t);
        unsigned char *data = (unsigned char *)make_data(t, n);
        memcpy(d.dims, dims, sizeof d.dims);
        d.type = t;
        d.spacing = spacing;
        d.origin = origin;
        d.data = data;
        d.data_size = bytes;
        assert_ok(isocast_volume_create(&v, &d));
        assert_non_null(v);
        /* Copied: the caller's buffer may change or go away at once. */
        memset(data, 0xA5, bytes);
        free(data);
        check_volume(v, t, dims, &spacing, &origin, 0);
        isocast_volume_release(v);
    }
}

static void create_borrowed_every_type(void **state)
{
    const uint32_t dims[3] = {3, 4, 5};
    const isocast_vec3f spacing = {1.0f, 1.0f, 1.0f}, origin = {0.0f, 0.0f, 0.0f};
    size_t k, n = 3 * 4 * 5;
    (void)state;
    for (k = 0; k < NUM_TYPES; k++) {
        isocast_scalar_type t = all_types[k];
        isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
        isocast_volume *v = NULL;
        release_tracker tr = {0, NULL, NULL};
        void *data = make_data(t, n);
        memcpy(d.dims, dims, sizeof d.dims);
        d.type = t;                     /* spacing 0 => 1, origin 0 */
        d.data = data;
        d.data_size = n * isocast_scalar_size(t) + 1;   /* more than needed is fine */
        d.release_fn = on_release;
        d.release_user_data = &tr;
        assert_ok(isocast_volume_create(&v, &d));
        assert_int_equal(tr.calls, 0);
        check_volume(v, t, dims, &spacing, &origin, 1);
        isocast_volume_release(v);
        assert_int_equal(tr.calls, 1);
        assert_ptr_equal(tr.last_data, data);
        assert_ptr_equal(tr.last_user, &tr);
        free(data);
    }
}

static void create_single_sample(void **state)
{
    const float one = 7.5f;
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    isocast_volume *v = NULL;
    double got = 0.0;
    (void)state;
    d.dims[0] = d.dims[1] = d.dims[2] = 1;
    d.type = ISOCAST_SCALAR_F32;
    d.data = &one;
    d.data_size = sizeof one;
    assert_ok(isocast_volume_create(&v, &d));
    assert_ok(isocast_volume_get_value(v, 0, 0, 0, &got));
    assert_true(got == 7.5);
    assert_ok(isocast_volume_get_info(v, &info));
    assert_true(info.value_min == 7.5 && info.value_max == 7.5);
    isocast_volume_release(v);
}

/* ---- non-finite samples ------------------------------------------------------------ */

static void nonfinite_samples(void **state)
{
    /* 4x2x2 = 16 floats, 4 of them non-finite. */
    float f[16];
    double dd[16];
    int k, pass;
    (void)state;
    for (k = 0; k < 16; k++) { f[k] = (float)(k - 5); dd[k] = k - 5; }
    f[0] = NAN; f[3] = INFINITY; f[7] = -INFINITY; f[15] = NAN;     /* hides -5, -2, 2, 10 */
    dd[0] = NAN; dd[3] = INFINITY; dd[7] = -INFINITY; dd[15] = NAN;
    for (pass = 0; pass < 4; pass++) {                 /* f32/f64 x copied/borrowed */
        isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
        isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
        isocast_volume *v = NULL;
        release_tracker tr = {0, NULL, NULL};
        double got = 0.0;
        int f64 = pass & 1;
        d.dims[0] = 4; d.dims[1] = 2; d.dims[2] = 2;
        d.type = f64 ? ISOCAST_SCALAR_F64 : ISOCAST_SCALAR_F32;
        d.data = f64 ? (const void *)dd : (const void *)f;
        d.data_size = f64 ? sizeof dd : sizeof f;
        if (pass & 2) { d.release_fn = on_release; d.release_user_data = &tr; }
        assert_ok(isocast_volume_create(&v, &d));
        assert_ok(isocast_volume_get_info(v, &info));
        assert_int_equal(info.nonfinite_count, 4);
        assert_true(info.value_min == -4.0);     /* finite samples only */
        assert_true(info.value_max == 9.0);
        assert_int_equal(info.borrowed, (pass & 2) ? 1 : 0);
        /* Non-finite samples read back as stored. */
        assert_ok(isocast_volume_get_value(v, 0, 0, 0, &got));
        assert_true(isnan(got));
        assert_ok(isocast_volume_get_value(v, 3, 0, 0, &got));
        assert_true(got == INFINITY);
        assert_ok(isocast_volume_get_value(v, 3, 1, 0, &got));
        assert_true(got == -INFINITY);
        assert_ok(isocast_volume_get_value(v, 1, 0, 0, &got));
        assert_true(got == -4.0);
        isocast_volume_release(v);
        assert_int_equal(tr.calls, (pass & 2) ? 1 : 0);
    }
}

static void all_nonfinite_gives_nan_range(void **state)
{
    float f[8];
    isocast_volume_desc d = small_desc(f);
    isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
    isocast_volume *v = NULL;
    int k;
    (void)state;
    for (k = 0; k < 8; k++) f[k] = (k & 1) ? NAN : INFINITY;
    assert_ok(isocast_volume_create(&v, &d));
    assert_ok(isocast_volume_get_info(v, &info));
    assert_int_equal(info.nonfinite_count, 8);
    assert_true(isnan(info.value_min));
    assert_true(isnan(info.value_max));
    isocast_volume_release(v);
}

/* ---- borrowed data lifetime ------------------------------------------------------------ */

static void borrowed_released_after_last_reference(void **state)
{
    float f[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    isocast_volume_desc d = small_desc(f);
    isocast_volume *v = NULL;
    release_tracker tr = {0, NULL, NULL};
    (void)state;
    d.release_fn = on_release;
    d.release_user_data = &tr;
    assert_ok(isocast_volume_create(&v, &d));
    assert_ptr_equal(isocast_volume_retain(v), v);
    assert_ptr_equal(isocast_volume_retain(v), v);
    isocast_volume_release(v);
    isocast_volume_release(v);
    assert_int_equal(tr.calls, 0);
    isocast_volume_release(v);             /* the last one */
    assert_int_equal(tr.calls, 1);
    assert_ptr_equal(tr.last_data, f);
}

static void borrowed_kept_alive_by_index(void **state)
{
    /* 9^3 so the index has several blocks. */
    enum { N = 9 };
    float *f = (float *)malloc(N * N * N * sizeof(float));
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *v = NULL;
    isocast_index *x = NULL, *x2 = NULL;
    isocast_index_info ii = ISOCAST_INDEX_INFO_INIT;
    release_tracker tr = {0, NULL, NULL};
    int k;
    (void)state;
    assert_non_null(f);
    for (k = 0; k < N * N * N; k++) f[k] = (float)(k % 17);
    d.dims[0] = d.dims[1] = d.dims[2] = N;
    d.type = ISOCAST_SCALAR_F32;
    d.data = f;
    d.data_size = N * N * N * sizeof(float);
    d.release_fn = on_release;
    d.release_user_data = &tr;
    assert_ok(isocast_volume_create(&v, &d));
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_index_build(&x2, v, NULL));
    isocast_volume_release(v);                   /* two indices still hold it */
    assert_int_equal(tr.calls, 0);
    assert_ok(isocast_index_get_info(x, &ii));   /* and it is still usable */
    assert_true(ii.sample_bytes >= (uint64_t)N * N * N * sizeof(float));
    isocast_index_release(x);
    assert_int_equal(tr.calls, 0);
    isocast_index_release(x2);
    assert_int_equal(tr.calls, 1);
    assert_ptr_equal(tr.last_data, f);
    free(f);
}

static void borrowed_not_released_on_failed_create(void **state)
{
    float f[8] = {0};
    release_tracker tr = {0, NULL, NULL};
    isocast_volume_desc d;
    (void)state;

    d = small_desc(f); d.release_fn = on_release; d.release_user_data = &tr;
    d.data_size = sizeof f - 1;                                 /* too small */
    expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);

    d = small_desc(f); d.release_fn = on_release; d.release_user_data = &tr;
    d.type = (isocast_scalar_type)77;                           /* unknown type */
    expect_create_fails(&d, ISOCAST_ERR_UNSUPPORTED);

    d = small_desc(f); d.release_fn = on_release; d.release_user_data = &tr;
    d.spacing.y = -1.0f;                                        /* bad spacing */
    expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);

    d = small_desc(f); d.release_fn = on_release; d.release_user_data = &tr;
    d.reserved[3] = 1;
    expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);

    d = small_desc(f); d.release_fn = on_release; d.release_user_data = &tr;
    d.size = 0;
    expect_create_fails(&d, ISOCAST_ERR_ABI_MISMATCH);

    d = small_desc(f); d.release_fn = on_release; d.release_user_data = &tr;
    d.dims[1] = 0;
    expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);

    assert_int_equal(tr.calls, 0);
}

/* ---- descriptor errors ---------------------------------------------------------------- */

static void null_arguments(void **state)
{
    float f[8] = {0};
    isocast_volume_desc d = small_desc(f);
    (void)state;
    prime_message();
    assert_int_equal(isocast_volume_create(NULL, &d), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_fresh_message();
    expect_create_fails(NULL, ISOCAST_ERR_INVALID_ARGUMENT);      /* desc NULL, *out cleared */
    assert_null(isocast_volume_retain(NULL));
    isocast_volume_release(NULL);                /* no-op */
}

static void size_zero_is_abi_mismatch(void **state)
{
    float f[8] = {0};
    isocast_volume_desc d = small_desc(f);
    (void)state;
    d.size = 0;                                   /* memset instead of _INIT */
    expect_create_fails(&d, ISOCAST_ERR_ABI_MISMATCH);
    memset(&d, 0, sizeof d);
    expect_create_fails(&d, ISOCAST_ERR_ABI_MISMATCH);
    d = small_desc(f);
    d.size = offsetof(isocast_volume_desc, reserved) - 1;   /* smaller than the first layout */
    expect_create_fails(&d, ISOCAST_ERR_ABI_MISMATCH);
}

/* A caller built against a newer header: a desc with fields we do not know. */
typedef struct newer_desc {
    isocast_volume_desc base;
    uint64_t            future[3];
} newer_desc;

static void newer_caller_desc(void **state)
{
    float f[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    newer_desc nd;
    isocast_volume *v = NULL;
    double got = 0.0;
    (void)state;
    memset(&nd, 0, sizeof nd);
    nd.base = small_desc(f);
    nd.base.size = sizeof nd;

    /* New fields left at zero (= "old behaviour"): accepted. */
    assert_ok(isocast_volume_create(&v, &nd.base));
    assert_ok(isocast_volume_get_value(v, 1, 1, 1, &got));
    assert_true(got == 8.0);
    isocast_volume_release(v);

    /* A new field set: the library cannot honour it. */
    nd.future[2] = 1;
    expect_create_fails(&nd.base, ISOCAST_ERR_ABI_MISMATCH);
    nd.future[2] = 0;
    nd.future[0] = 0x100;
    expect_create_fails(&nd.base, ISOCAST_ERR_ABI_MISMATCH);
}

static void reserved_nonzero(void **state)
{
    float f[8] = {0};
    int k;
    (void)state;
    for (k = 0; k < 4; k++) {
        isocast_volume_desc d = small_desc(f);
        d.reserved[k] = 1ull << (k * 16);
        expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
    }
}

static void unknown_type(void **state)
{
    float f[8] = {0};
    isocast_volume_desc d = small_desc(f);
    (void)state;
    d.type = (isocast_scalar_type)0;
    expect_create_fails(&d, ISOCAST_ERR_UNSUPPORTED);
    d.type = (isocast_scalar_type)6;
    expect_create_fails(&d, ISOCAST_ERR_UNSUPPORTED);
    d.type = (isocast_scalar_type)-1;
    expect_create_fails(&d, ISOCAST_ERR_UNSUPPORTED);
}

static void bad_dims(void **state)
{
    static float big[8];        /* data_size lies for the huge dims: they must be rejected first */
    isocast_volume_desc d;
    int a;
    (void)state;
    for (a = 0; a < 3; a++) {
        d = small_desc(big);
        d.dims[a] = 0;
        expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
        d = small_desc(big);
        d.dims[a] = 2147483648u;                   /* 2^31 */
        d.data_size = SIZE_MAX;
        expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
        d = small_desc(big);
        d.dims[a] = UINT32_MAX;
        d.data_size = SIZE_MAX;
        expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
    }
    /* Each axis in range, the product (2.8e14) above the 2^40 limit. */
    d = small_desc(big);
    d.dims[0] = d.dims[1] = d.dims[2] = 65535u;
    d.type = ISOCAST_SCALAR_U8;
    d.data_size = SIZE_MAX;
    expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
}

static void bad_data(void **state)
{
    float f[8] = {0};
    isocast_volume_desc d;
    (void)state;
    d = small_desc(f);
    d.data = NULL;
    expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
    d = small_desc(f);
    d.data_size = 0;
    expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
    d = small_desc(f);
    d.data_size = sizeof f - 1;
    expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
    d = small_desc(f);
    d.type = ISOCAST_SCALAR_F64;                  /* now 64 bytes are needed */
    expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
}

static void bad_spacing(void **state)
{
    float f[8] = {0};
    const float bad[] = {-1.0f, -1e-30f, NAN, INFINITY, -INFINITY};
    size_t k;
    int a;
    (void)state;
    for (a = 0; a < 3; a++)
        for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            isocast_volume_desc d = small_desc(f);
            float *s = a == 0 ? &d.spacing.x : a == 1 ? &d.spacing.y : &d.spacing.z;
            *s = bad[k];
            expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
        }
}

/* A NaN or infinite origin is refused by every maker of volumes: copied and
 * borrowed creation, the raw and NRRD loaders (a regression: only the
 * spacing was checked, and a standard-mode render of such a volume cast
 * floor(NaN) to uint32_t).  The borrowed data is not released on failure. */
static void bad_origin(void **state)
{
    float f[8] = {0};
    const float bad[] = {NAN, -NAN, INFINITY, -INFINITY};
    release_tracker tr = {0, NULL, NULL};
    size_t k;
    int a, borrowed;
    (void)state;
    for (borrowed = 0; borrowed <= 1; borrowed++)
        for (a = 0; a < 3; a++)
            for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
                isocast_volume_desc d = small_desc(f);
                float *o = a == 0 ? &d.origin.x : a == 1 ? &d.origin.y : &d.origin.z;
                if (borrowed) { d.release_fn = on_release; d.release_user_data = &tr; }
                *o = bad[k];
                expect_create_fails(&d, ISOCAST_ERR_INVALID_ARGUMENT);
                assert_non_null(strstr(isocast_last_error_message(), "origin"));
            }
    assert_int_equal(tr.calls, 0);
    /* the largest finite floats are fine: the far corner stays finite in double */
    {
        isocast_volume_desc d = small_desc(f);
        isocast_volume *v = NULL;
        isocast_volume_info info = ISOCAST_VOLUME_INFO_INIT;
        d.origin.x = 3.4e38f; d.origin.y = -3.4e38f;
        d.spacing.x = 3.4e38f;
        assert_ok(isocast_volume_create(&v, &d));
        assert_ok(isocast_volume_get_info(v, &info));
        assert_true(info.origin.x == 3.4e38f && info.origin.y == -3.4e38f && info.spacing.x == 3.4e38f);
        isocast_volume_release(v);
    }
}

static void bad_origin_raw(void **state)
{
    static const unsigned char bytes[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    const float bad[] = {NAN, INFINITY, -INFINITY};
    size_t k;
    (void)state;
    tu_write_file("origin.raw", bytes, sizeof bytes);
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        isocast_raw_desc d = ISOCAST_RAW_DESC_INIT;
        isocast_volume *v = (isocast_volume *)(uintptr_t)1;
        d.path = "origin.raw";
        d.dims[0] = d.dims[1] = d.dims[2] = 2;
        d.type = ISOCAST_SCALAR_U8;
        d.origin.z = bad[k];
        prime_message();
        assert_int_equal(isocast_volume_load_raw(&v, &d), ISOCAST_ERR_INVALID_ARGUMENT);
        assert_null(v);
        assert_fresh_message();
        assert_non_null(strstr(isocast_last_error_message(), "origin"));
        d.origin.z = 0.0f;
        assert_ok(isocast_volume_load_raw(&v, &d));      /* the same file is fine otherwise */
        isocast_volume_release(v);
    }
    remove("origin.raw");
}

/* NRRD holds doubles: a NaN origin, or a far corner origin + (n-1) spacing
 * beyond the doubles, is refused too (the latter by the volume's check). */
static void bad_origin_nrrd(void **state)
{
    static const char *const headers[] = {
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspace origin: (nan,0,0)\nencoding: raw\n\n",
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspace origin: (0,inf,0)\nencoding: raw\n\n",
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 2 2\nspacings: 1e308 1 1\n"
        "space origin: (1e308,0,0)\nencoding: raw\n\n",
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 3\nspacings: 1 1 1.5e308\n"
        "space origin: (0,0,-1e308)\nencoding: raw\n\n"};
    unsigned char file[512];
    size_t k;
    (void)state;
    for (k = 0; k < sizeof headers / sizeof headers[0]; k++) {
        size_t h = strlen(headers[k]);
        isocast_volume *v = (isocast_volume *)(uintptr_t)1;
        isocast_status st;
        memcpy(file, headers[k], h);
        memset(file + h, 7, 32);                           /* enough samples for every header */
        tu_write_file("origin.nrrd", file, h + 32);
        prime_message();
        st = isocast_volume_load_nrrd(&v, "origin.nrrd");
        if (st == ISOCAST_OK) isocast_volume_release(v);
        /* the parser refuses nan and inf; the far corners parse and are refused */
        if (st != (k < 2 ? ISOCAST_ERR_FORMAT : ISOCAST_ERR_INVALID_ARGUMENT))
            fail_msg("header %zu: %s (%s)", k, isocast_status_name(st), isocast_last_error_message());
        assert_null(v);
        assert_fresh_message();
    }
    remove("origin.nrrd");
}

/* ---- get_info / get_value -------------------------------------------------------------- */

static void get_value_errors(void **state)
{
    float f[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    isocast_volume_desc d = small_desc(f);
    isocast_volume *v = NULL;
    double got;
    (void)state;
    d.dims[0] = 4; d.dims[1] = 2; d.dims[2] = 1;
    assert_ok(isocast_volume_create(&v, &d));
    assert_ok(isocast_volume_get_value(v, 3, 1, 0, &got));
    assert_true(got == 7.0);

    got = 99.0; prime_message();
    assert_int_equal(isocast_volume_get_value(v, 4, 0, 0, &got), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_true(got == 0.0); assert_fresh_message();
    got = 99.0; prime_message();
    assert_int_equal(isocast_volume_get_value(v, 0, 2, 0, &got), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_true(got == 0.0); assert_fresh_message();
    got = 99.0; prime_message();
    assert_int_equal(isocast_volume_get_value(v, 0, 0, 1, &got), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_true(got == 0.0); assert_fresh_message();
    prime_message();
    assert_int_equal(isocast_volume_get_value(v, UINT32_MAX, UINT32_MAX, UINT32_MAX, &got),
                     ISOCAST_ERR_INVALID_ARGUMENT);
    assert_fresh_message();
    prime_message();
    assert_int_equal(isocast_volume_get_value(v, 0, 0, 0, NULL), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_fresh_message();
    got = 99.0;
    assert_int_equal(isocast_volume_get_value(NULL, 0, 0, 0, &got), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_true(got == 0.0);
    isocast_volume_release(v);
}

static void get_info_versioning(void **state)
{
    float f[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    isocast_volume_desc d = small_desc(f);
    isocast_volume *v = NULL;
    isocast_volume_info info;
    union { isocast_volume_info info; unsigned char bytes[sizeof(isocast_volume_info) + 32]; } big;
    size_t k;
    (void)state;
    assert_ok(isocast_volume_create(&v, &d));

    /* Too small to be any published version. */
    memset(&info, 0, sizeof info);
    prime_message();
    assert_int_equal(isocast_volume_get_info(v, &info), ISOCAST_ERR_ABI_MISMATCH);
    assert_fresh_message();
    info.size = sizeof(size_t);
    prime_message();
    assert_int_equal(isocast_volume_get_info(v, &info), ISOCAST_ERR_ABI_MISMATCH);
    assert_fresh_message();
    prime_message();
    assert_int_equal(isocast_volume_get_info(v, NULL), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_fresh_message();
    info.size = sizeof info;
    prime_message();
    assert_int_equal(isocast_volume_get_info(NULL, &info), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_fresh_message();

    /* An older caller: only the first out->size bytes are written. */
    memset(&big, 0xAB, sizeof big);
    big.info.size = offsetof(isocast_volume_info, value_max);
    assert_ok(isocast_volume_get_info(v, &big.info));
    assert_int_equal(big.info.size, offsetof(isocast_volume_info, value_max));
    assert_int_equal(big.info.dims[0], 2);
    assert_true(big.info.value_min == 0.0);
    for (k = offsetof(isocast_volume_info, value_max); k < sizeof big; k++)
        if (big.bytes[k] != 0xAB) fail_msg("byte %zu past out->size was written", k);

    /* A newer caller: its unknown tail is zeroed, not left as garbage. */
    memset(&big, 0xAB, sizeof big);
    big.info.size = sizeof big;
    assert_ok(isocast_volume_get_info(v, &big.info));
    assert_int_equal(big.info.size, sizeof big);
    assert_true(big.info.value_max == 7.0);
    for (k = sizeof(isocast_volume_info); k < sizeof big; k++)
        if (big.bytes[k] != 0) fail_msg("byte %zu of a newer caller's tail is 0x%02x", k, big.bytes[k]);
    isocast_volume_release(v);
}

/* ---- status names, scalar sizes, version ------------------------------------------------ */

static void status_names(void **state)
{
    static const struct { isocast_status st; const char *name; } known[] = {
        {ISOCAST_OK, "ISOCAST_OK"},
        {ISOCAST_ERR_INVALID_ARGUMENT, "ISOCAST_ERR_INVALID_ARGUMENT"},
        {ISOCAST_ERR_OUT_OF_MEMORY, "ISOCAST_ERR_OUT_OF_MEMORY"},
        {ISOCAST_ERR_INVALID_OPERATION, "ISOCAST_ERR_INVALID_OPERATION"},
        {ISOCAST_ERR_UNSUPPORTED, "ISOCAST_ERR_UNSUPPORTED"},
        {ISOCAST_ERR_IO, "ISOCAST_ERR_IO"},
        {ISOCAST_ERR_CANCELLED, "ISOCAST_ERR_CANCELLED"},
        {ISOCAST_ERR_TIMEOUT, "ISOCAST_ERR_TIMEOUT"},
        {ISOCAST_ERR_ABI_MISMATCH, "ISOCAST_ERR_ABI_MISMATCH"},
        {ISOCAST_ERR_FORMAT, "ISOCAST_ERR_FORMAT"},
        {ISOCAST_ERR_INTERNAL, "ISOCAST_ERR_INTERNAL"},
    };
    static const int unknown[] = {1, 2, -10, -11, -98, -100, 12345, -2147483647 - 1};
    size_t k, j;
    (void)state;
    /* The numbers themselves are ABI. */
    assert_int_equal(ISOCAST_OK, 0);
    assert_int_equal(ISOCAST_ERR_INVALID_ARGUMENT, -1);
    assert_int_equal(ISOCAST_ERR_OUT_OF_MEMORY, -2);
    assert_int_equal(ISOCAST_ERR_INVALID_OPERATION, -3);
    assert_int_equal(ISOCAST_ERR_UNSUPPORTED, -4);
    assert_int_equal(ISOCAST_ERR_IO, -5);
    assert_int_equal(ISOCAST_ERR_CANCELLED, -6);
    assert_int_equal(ISOCAST_ERR_TIMEOUT, -7);
    assert_int_equal(ISOCAST_ERR_ABI_MISMATCH, -8);
    assert_int_equal(ISOCAST_ERR_FORMAT, -9);
    assert_int_equal(ISOCAST_ERR_INTERNAL, -99);
    for (k = 0; k < sizeof known / sizeof known[0]; k++) {
        const char *n = isocast_status_name(known[k].st);
        assert_non_null(n);
        assert_string_equal(n, known[k].name);
        assert_ptr_equal(isocast_status_name(known[k].st), n);    /* static */
    }
    for (k = 0; k < sizeof unknown / sizeof unknown[0]; k++) {
        const char *n = isocast_status_name((isocast_status)unknown[k]);
        assert_non_null(n);
        assert_true(n[0] != '\0');
        for (j = 0; j < sizeof known / sizeof known[0]; j++)
            if (strcmp(n, known[j].name) == 0)
                fail_msg("unknown status %d named like a known one: %s", unknown[k], n);
    }
}

static void scalar_sizes(void **state)
{
    (void)state;
    assert_int_equal(isocast_scalar_size(ISOCAST_SCALAR_U8), 1);
    assert_int_equal(isocast_scalar_size(ISOCAST_SCALAR_U16), 2);
    assert_int_equal(isocast_scalar_size(ISOCAST_SCALAR_I16), 2);
    assert_int_equal(isocast_scalar_size(ISOCAST_SCALAR_F32), 4);
    assert_int_equal(isocast_scalar_size(ISOCAST_SCALAR_F64), 8);
    assert_int_equal(isocast_scalar_size((isocast_scalar_type)0), 0);
    assert_int_equal(isocast_scalar_size((isocast_scalar_type)6), 0);
    assert_int_equal(isocast_scalar_size((isocast_scalar_type)-1), 0);
    assert_int_equal(ISOCAST_SCALAR_U8, 1);
    assert_int_equal(ISOCAST_SCALAR_U16, 2);
    assert_int_equal(ISOCAST_SCALAR_I16, 3);
    assert_int_equal(ISOCAST_SCALAR_F32, 4);
    assert_int_equal(ISOCAST_SCALAR_F64, 5);
}

static void version(void **state)
{
    char buf[64];
    (void)state;
    assert_int_equal(isocast_version_number(), ISOCAST_VERSION_NUMBER);
    assert_non_null(isocast_version_string());
    assert_string_equal(isocast_version_string(), ISOCAST_VERSION_STRING);
    assert_int_equal(ISOCAST_VERSION_NUMBER,
                     ISOCAST_VERSION_MAJOR * 10000 + ISOCAST_VERSION_MINOR * 100 + ISOCAST_VERSION_PATCH);
    snprintf(buf, sizeof buf, "%d.%d.%d", ISOCAST_VERSION_MAJOR, ISOCAST_VERSION_MINOR,
             ISOCAST_VERSION_PATCH);
    assert_string_equal(isocast_version_string(), buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(create_copied_every_type),
        cmocka_unit_test(create_borrowed_every_type),
        cmocka_unit_test(create_single_sample),
        cmocka_unit_test(nonfinite_samples),
        cmocka_unit_test(all_nonfinite_gives_nan_range),
        cmocka_unit_test(borrowed_released_after_last_reference),
        cmocka_unit_test(borrowed_kept_alive_by_index),
        cmocka_unit_test(borrowed_not_released_on_failed_create),
        cmocka_unit_test(null_arguments),
        cmocka_unit_test(size_zero_is_abi_mismatch),
        cmocka_unit_test(newer_caller_desc),
        cmocka_unit_test(reserved_nonzero),
        cmocka_unit_test(unknown_type),
        cmocka_unit_test(bad_dims),
        cmocka_unit_test(bad_data),
        cmocka_unit_test(bad_spacing),
        cmocka_unit_test(bad_origin),
        cmocka_unit_test(bad_origin_raw),
        cmocka_unit_test(bad_origin_nrrd),
        cmocka_unit_test(get_value_errors),
        cmocka_unit_test(get_info_versioning),
        cmocka_unit_test(status_names),
        cmocka_unit_test(scalar_sizes),
        cmocka_unit_test(version),
    };
    return cmocka_run_group_tests_name("volume", tests, NULL, NULL);
}
