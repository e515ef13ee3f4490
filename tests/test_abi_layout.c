/* test_abi_layout.c - pins the size and the field offsets of every public
 * struct on LP64 (today's values; a change here is an ABI break unless it only
 * appends to a *_desc / *_info), and checks how the library treats a caller
 * compiled against an older, smaller isocast_volume_desc.
 *
 * The *_desc, *_info and *_stats structs are append-only: a field appended
 * at the end changes their size, which is compatible (the size field tells
 * old and new apart) but is recorded here on purpose -- add the new field's
 * offset and update the size in both tables below.  Any other change to a
 * pinned value is an ABI break.
 *
 * The pins are C99 static assertions (a negative array size fails the build
 * with the offending line) and, so that a failing value is also printed,
 * runtime assertions.  On a non-LP64 target the static part is skipped and the
 * runtime part is reported as skipped. */
#include "testutil.h"

#include <stdio.h>
#include <string.h>

#if defined(__LP64__) || defined(_LP64)
#  define ABI_LP64 1
#else
#  define ABI_LP64 0
#endif

#define ABI_CAT2(a, b) a##b
#define ABI_CAT(a, b) ABI_CAT2(a, b)
#define ABI_STATIC(cond) typedef char ABI_CAT(abi_check_line_, __LINE__)[(cond) ? 1 : -1]

/* Each entry: a struct, a field ("" for the whole struct), the expected value. */
#define SZ(T, n)     {#T, "", sizeof(T), n}
#define OF(T, f, n)  {#T, #f, offsetof(T, f), n}

#if ABI_LP64
/* ---- static pins (LP64) -------------------------------------------------- */
ABI_STATIC(sizeof(isocast_vec3f) == 12);
ABI_STATIC(offsetof(isocast_vec3f, y) == 4 && offsetof(isocast_vec3f, z) == 8);

ABI_STATIC(sizeof(isocast_volume_desc) == 112);
ABI_STATIC(offsetof(isocast_volume_desc, size) == 0);
ABI_STATIC(offsetof(isocast_volume_desc, dims) == 8);
ABI_STATIC(offsetof(isocast_volume_desc, type) == 20);
ABI_STATIC(offsetof(isocast_volume_desc, spacing) == 24);
ABI_STATIC(offsetof(isocast_volume_desc, origin) == 36);
ABI_STATIC(offsetof(isocast_volume_desc, data) == 48);
ABI_STATIC(offsetof(isocast_volume_desc, data_size) == 56);
ABI_STATIC(offsetof(isocast_volume_desc, release_fn) == 64);
ABI_STATIC(offsetof(isocast_volume_desc, release_user_data) == 72);
ABI_STATIC(offsetof(isocast_volume_desc, reserved) == 80);

ABI_STATIC(sizeof(isocast_raw_desc) == 104);
ABI_STATIC(offsetof(isocast_raw_desc, path) == 8);
ABI_STATIC(offsetof(isocast_raw_desc, dims) == 16);
ABI_STATIC(offsetof(isocast_raw_desc, type) == 28);
ABI_STATIC(offsetof(isocast_raw_desc, endian) == 32);
ABI_STATIC(offsetof(isocast_raw_desc, header_offset) == 40);
ABI_STATIC(offsetof(isocast_raw_desc, spacing) == 48);
ABI_STATIC(offsetof(isocast_raw_desc, origin) == 60);
ABI_STATIC(offsetof(isocast_raw_desc, reserved) == 72);

ABI_STATIC(sizeof(isocast_generator_desc) == 104);
ABI_STATIC(offsetof(isocast_generator_desc, generator) == 8);
ABI_STATIC(offsetof(isocast_generator_desc, dims) == 12);
ABI_STATIC(offsetof(isocast_generator_desc, type) == 24);
ABI_STATIC(offsetof(isocast_generator_desc, seed) == 32);
ABI_STATIC(offsetof(isocast_generator_desc, params) == 40);
ABI_STATIC(offsetof(isocast_generator_desc, num_threads) == 72);
ABI_STATIC(offsetof(isocast_generator_desc, reserved32) == 76);
ABI_STATIC(offsetof(isocast_generator_desc, reserved) == 80);

ABI_STATIC(sizeof(isocast_volume_info) == 96);
ABI_STATIC(offsetof(isocast_volume_info, dims) == 8);
ABI_STATIC(offsetof(isocast_volume_info, type) == 20);
ABI_STATIC(offsetof(isocast_volume_info, spacing) == 24);
ABI_STATIC(offsetof(isocast_volume_info, origin) == 36);
ABI_STATIC(offsetof(isocast_volume_info, value_min) == 48);
ABI_STATIC(offsetof(isocast_volume_info, value_max) == 56);
ABI_STATIC(offsetof(isocast_volume_info, suggested_isovalue) == 64);
ABI_STATIC(offsetof(isocast_volume_info, sample_bytes) == 72);
ABI_STATIC(offsetof(isocast_volume_info, borrowed) == 80);
ABI_STATIC(offsetof(isocast_volume_info, nonfinite_count) == 84);
ABI_STATIC(offsetof(isocast_volume_info, flags) == 88);    /* since 0.2 */
ABI_STATIC(offsetof(isocast_volume_info, format) == 92);

ABI_STATIC(sizeof(isocast_load_desc) == 48);               /* since 0.2 */
ABI_STATIC(offsetof(isocast_load_desc, format) == 8);
ABI_STATIC(offsetof(isocast_load_desc, flags) == 12);
ABI_STATIC(offsetof(isocast_load_desc, reserved) == 16);

ABI_STATIC(sizeof(isocast_index_desc) == 48);
ABI_STATIC(offsetof(isocast_index_desc, block_size) == 8);
ABI_STATIC(offsetof(isocast_index_desc, num_threads) == 12);
ABI_STATIC(offsetof(isocast_index_desc, reserved) == 16);

ABI_STATIC(sizeof(isocast_index_info) == 72);
ABI_STATIC(offsetof(isocast_index_info, block_size) == 8);
ABI_STATIC(offsetof(isocast_index_info, blocks) == 12);
ABI_STATIC(offsetof(isocast_index_info, num_blocks) == 24);
ABI_STATIC(offsetof(isocast_index_info, num_bono_nodes) == 32);
ABI_STATIC(offsetof(isocast_index_info, bono_depth) == 40);
ABI_STATIC(offsetof(isocast_index_info, reserved32) == 44);
ABI_STATIC(offsetof(isocast_index_info, index_bytes) == 48);
ABI_STATIC(offsetof(isocast_index_info, sample_bytes) == 56);
ABI_STATIC(offsetof(isocast_index_info, build_ms) == 64);

ABI_STATIC(sizeof(isocast_frame_stats) == 192);
ABI_STATIC(offsetof(isocast_frame_stats, frame_id) == 8);
ABI_STATIC(offsetof(isocast_frame_stats, width) == 16);
ABI_STATIC(offsetof(isocast_frame_stats, height) == 20);
ABI_STATIC(offsetof(isocast_frame_stats, num_threads) == 24);
ABI_STATIC(offsetof(isocast_frame_stats, render_mode) == 28);
ABI_STATIC(offsetof(isocast_frame_stats, rays_cast) == 32);
ABI_STATIC(offsetof(isocast_frame_stats, misses) == 64);
ABI_STATIC(offsetof(isocast_frame_stats, resumed) == 128);
ABI_STATIC(offsetof(isocast_frame_stats, time_phase1_ms) == 136);
ABI_STATIC(offsetof(isocast_frame_stats, time_total_ms) == 160);
ABI_STATIC(offsetof(isocast_frame_stats, evaluations) == 168);
ABI_STATIC(offsetof(isocast_frame_stats, hybrid_k) == 176);
ABI_STATIC(offsetof(isocast_frame_stats, nodes_listed) == 184);

ABI_STATIC(sizeof(isocast_query_desc) == 64);
ABI_STATIC(offsetof(isocast_query_desc, flags) == 28);
ABI_STATIC(sizeof(isocast_ray) == 64);
ABI_STATIC(sizeof(isocast_ray_hit) == 40);
ABI_STATIC(offsetof(isocast_ray_hit, normal) == 24);

ABI_STATIC(sizeof(isocast_thread_stats) == 72);
ABI_STATIC(offsetof(isocast_thread_stats, rays_cast) == 8);
ABI_STATIC(offsetof(isocast_thread_stats, tasks) == 48);
ABI_STATIC(offsetof(isocast_thread_stats, time_phase1_ms) == 56);
ABI_STATIC(offsetof(isocast_thread_stats, time_phase2_ms) == 64);

ABI_STATIC(sizeof(isocast_frame_info) == 72);
ABI_STATIC(offsetof(isocast_frame_info, frame_id) == 8);
ABI_STATIC(offsetof(isocast_frame_info, event) == 16);
ABI_STATIC(offsetof(isocast_frame_info, status) == 20);
ABI_STATIC(offsetof(isocast_frame_info, progress) == 24);
ABI_STATIC(offsetof(isocast_frame_info, tiles_done) == 28);
ABI_STATIC(offsetof(isocast_frame_info, tiles_total) == 32);
ABI_STATIC(offsetof(isocast_frame_info, width) == 36);
ABI_STATIC(offsetof(isocast_frame_info, height) == 40);
ABI_STATIC(offsetof(isocast_frame_info, rgba8) == 48);
ABI_STATIC(offsetof(isocast_frame_info, depth) == 56);
ABI_STATIC(offsetof(isocast_frame_info, stats) == 64);

/* Enums cross the ABI as int. */
ABI_STATIC(sizeof(isocast_status) == 4 && sizeof(isocast_scalar_type) == 4 &&
           sizeof(isocast_frame_event) == 4 && sizeof(isocast_param) == 4);
#endif

/* ---- runtime pins: every field, printed on mismatch ------------------------ */

typedef struct pin {
    const char *type, *field;
    size_t      got, want;
} pin;

static const pin pins[] = {
    SZ(isocast_vec3f, 12),
    OF(isocast_vec3f, x, 0), OF(isocast_vec3f, y, 4), OF(isocast_vec3f, z, 8),

    SZ(isocast_volume_desc, 112),
    OF(isocast_volume_desc, size, 0), OF(isocast_volume_desc, dims, 8), OF(isocast_volume_desc, type, 20),
    OF(isocast_volume_desc, spacing, 24), OF(isocast_volume_desc, origin, 36),
    OF(isocast_volume_desc, data, 48), OF(isocast_volume_desc, data_size, 56),
    OF(isocast_volume_desc, release_fn, 64), OF(isocast_volume_desc, release_user_data, 72),
    OF(isocast_volume_desc, reserved, 80),

    SZ(isocast_raw_desc, 104),
    OF(isocast_raw_desc, size, 0), OF(isocast_raw_desc, path, 8), OF(isocast_raw_desc, dims, 16),
    OF(isocast_raw_desc, type, 28), OF(isocast_raw_desc, endian, 32),
    OF(isocast_raw_desc, header_offset, 40), OF(isocast_raw_desc, spacing, 48),
    OF(isocast_raw_desc, origin, 60), OF(isocast_raw_desc, reserved, 72),

    SZ(isocast_generator_desc, 104),
    OF(isocast_generator_desc, size, 0), OF(isocast_generator_desc, generator, 8),
    OF(isocast_generator_desc, dims, 12), OF(isocast_generator_desc, type, 24),
    OF(isocast_generator_desc, seed, 32), OF(isocast_generator_desc, params, 40),
    OF(isocast_generator_desc, num_threads, 72), OF(isocast_generator_desc, reserved32, 76),
    OF(isocast_generator_desc, reserved, 80),

    SZ(isocast_volume_info, 96),
    OF(isocast_volume_info, size, 0), OF(isocast_volume_info, dims, 8), OF(isocast_volume_info, type, 20),
    OF(isocast_volume_info, spacing, 24), OF(isocast_volume_info, origin, 36),
    OF(isocast_volume_info, value_min, 48), OF(isocast_volume_info, value_max, 56),
    OF(isocast_volume_info, suggested_isovalue, 64), OF(isocast_volume_info, sample_bytes, 72),
    OF(isocast_volume_info, borrowed, 80), OF(isocast_volume_info, nonfinite_count, 84),
    OF(isocast_volume_info, flags, 88), OF(isocast_volume_info, format, 92),

    SZ(isocast_load_desc, 48),
    OF(isocast_load_desc, size, 0), OF(isocast_load_desc, format, 8), OF(isocast_load_desc, flags, 12),
    OF(isocast_load_desc, reserved, 16),

    SZ(isocast_index_desc, 48),
    OF(isocast_index_desc, size, 0), OF(isocast_index_desc, block_size, 8),
    OF(isocast_index_desc, num_threads, 12), OF(isocast_index_desc, reserved, 16),

    SZ(isocast_index_info, 72),
    OF(isocast_index_info, size, 0), OF(isocast_index_info, block_size, 8), OF(isocast_index_info, blocks, 12),
    OF(isocast_index_info, num_blocks, 24), OF(isocast_index_info, num_bono_nodes, 32),
    OF(isocast_index_info, bono_depth, 40), OF(isocast_index_info, reserved32, 44),
    OF(isocast_index_info, index_bytes, 48), OF(isocast_index_info, sample_bytes, 56),
    OF(isocast_index_info, build_ms, 64),

    SZ(isocast_frame_stats, 192),
    OF(isocast_frame_stats, size, 0), OF(isocast_frame_stats, frame_id, 8),
    OF(isocast_frame_stats, width, 16), OF(isocast_frame_stats, height, 20),
    OF(isocast_frame_stats, num_threads, 24), OF(isocast_frame_stats, render_mode, 28),
    OF(isocast_frame_stats, rays_cast, 32), OF(isocast_frame_stats, traversal_steps, 40),
    OF(isocast_frame_stats, cells_tested, 48), OF(isocast_frame_stats, hits, 56),
    OF(isocast_frame_stats, misses, 64), OF(isocast_frame_stats, bono_nodes_visited, 72),
    OF(isocast_frame_stats, blocks_projected, 80), OF(isocast_frame_stats, lists_empty, 88),
    OF(isocast_frame_stats, lists_partial, 96), OF(isocast_frame_stats, lists_full, 104),
    OF(isocast_frame_stats, miss_after_partial, 112), OF(isocast_frame_stats, miss_after_full, 120),
    OF(isocast_frame_stats, resumed, 128), OF(isocast_frame_stats, time_phase1_ms, 136),
    OF(isocast_frame_stats, time_schedule_ms, 144), OF(isocast_frame_stats, time_phase2_ms, 152),
    OF(isocast_frame_stats, time_total_ms, 160), OF(isocast_frame_stats, evaluations, 168),
    OF(isocast_frame_stats, hybrid_k, 176), OF(isocast_frame_stats, nodes_listed, 184),

    SZ(isocast_thread_stats, 72),
    OF(isocast_thread_stats, size, 0), OF(isocast_thread_stats, rays_cast, 8),
    OF(isocast_thread_stats, traversal_steps, 16), OF(isocast_thread_stats, cells_tested, 24),
    OF(isocast_thread_stats, hits, 32), OF(isocast_thread_stats, blocks_projected, 40),
    OF(isocast_thread_stats, tasks, 48), OF(isocast_thread_stats, time_phase1_ms, 56),
    OF(isocast_thread_stats, time_phase2_ms, 64),

    SZ(isocast_frame_info, 72),
    OF(isocast_frame_info, size, 0), OF(isocast_frame_info, frame_id, 8), OF(isocast_frame_info, event, 16),
    OF(isocast_frame_info, status, 20), OF(isocast_frame_info, progress, 24),
    OF(isocast_frame_info, tiles_done, 28), OF(isocast_frame_info, tiles_total, 32),
    OF(isocast_frame_info, width, 36), OF(isocast_frame_info, height, 40),
    OF(isocast_frame_info, rgba8, 48), OF(isocast_frame_info, depth, 56), OF(isocast_frame_info, stats, 64),
};

static void struct_layouts_lp64(void **state)
{
    size_t k;
    int bad = 0;
    (void)state;
    if (!ABI_LP64) skip();
    for (k = 0; k < sizeof pins / sizeof pins[0]; k++)
        if (pins[k].got != pins[k].want) {
            print_error("%s%s%s is %zu, pinned %zu\n", pins[k].type, pins[k].field[0] ? "." : "",
                        pins[k].field[0] ? pins[k].field : " size", pins[k].got, pins[k].want);
            bad++;
        }
    assert_int_equal(bad, 0);
}

/* The _INIT macros set .size to the struct's size and zero the rest. */
static void init_macros(void **state)
{
    isocast_volume_desc vd = ISOCAST_VOLUME_DESC_INIT;
    isocast_raw_desc rd = ISOCAST_RAW_DESC_INIT;
    isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume_info vi = ISOCAST_VOLUME_INFO_INIT;
    isocast_index_desc xd = ISOCAST_INDEX_DESC_INIT;
    isocast_index_info xi = ISOCAST_INDEX_INFO_INIT;
    isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
    isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
    isocast_load_desc ld = ISOCAST_LOAD_DESC_INIT;
    (void)state;
    assert_int_equal(vd.size, sizeof vd);
    assert_int_equal(rd.size, sizeof rd);
    assert_int_equal(gd.size, sizeof gd);
    assert_int_equal(vi.size, sizeof vi);
    assert_int_equal(xd.size, sizeof xd);
    assert_int_equal(xi.size, sizeof xi);
    assert_int_equal(fs.size, sizeof fs);
    assert_int_equal(ts.size, sizeof ts);
    assert_int_equal(ld.size, sizeof ld);
    assert_int_equal(ld.format, ISOCAST_FORMAT_AUTO);
    assert_int_equal(ld.flags, 0);
    assert_null(vd.data);
    assert_null(vd.release_fn);
    assert_int_equal(vd.reserved[3], 0);
    assert_int_equal(xd.reserved[3], 0);
    /* ISOCAST_HAS_FIELD against a struct of today's size and a shorter one. */
    assert_true(ISOCAST_HAS_FIELD(&vi, isocast_volume_info, nonfinite_count));
    vi.size = offsetof(isocast_volume_info, nonfinite_count);
    assert_false(ISOCAST_HAS_FIELD(&vi, isocast_volume_info, nonfinite_count));
    assert_true(ISOCAST_HAS_FIELD(&vi, isocast_volume_info, borrowed));
    /* a 0.1 caller's info ends before the fields of 0.2 */
    vi.size = 88;
    assert_true(ISOCAST_HAS_FIELD(&vi, isocast_volume_info, nonfinite_count));
    assert_false(ISOCAST_HAS_FIELD(&vi, isocast_volume_info, flags));
}

/* What a frame callback is handed: info->size is the library's sizeof. */
static int size_fn(const isocast_frame_info *info, void *user_data)
{
    if (info->event == ISOCAST_FRAME_DONE) *(size_t *)user_data = info->size;
    return 0;
}

static void frame_info_size(void **state)
{
    isocast_generator_desc g = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume *v = NULL;
    isocast_index *x = NULL;
    isocast_renderer *r = NULL;
    size_t size = 0;
    (void)state;
    g.generator = ISOCAST_GEN_SPHERE;
    g.dims[0] = g.dims[1] = g.dims[2] = 8;
    g.num_threads = 1;
    assert_ok(isocast_volume_generate(&v, &g));
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_renderer_create(&r, x));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_WIDTH, 4));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_IMAGE_HEIGHT, 4));
    assert_ok(isocast_renderer_set_int(r, ISOCAST_PARAM_NUM_THREADS, 1));
    assert_ok(isocast_renderer_render_sync(r, size_fn, &size));
    assert_int_equal(size, sizeof(isocast_frame_info));
    isocast_renderer_release(r);
    isocast_index_release(x);
    isocast_volume_release(v);
}

/* A caller compiled against a "first version" of isocast_volume_desc that
 * ended after release_user_data (no reserved words).  The library's frozen V1
 * size is 112 (today's full struct, reserved included), so this 80-byte desc
 * is smaller than any published version and is rejected with ABI_MISMATCH;
 * only a desc of at least 112 bytes is accepted.  Were V1 ever redefined as the
 * struct without `reserved`, this test is the place that has to change. */
typedef struct first_version_volume_desc {
    size_t              size;
    uint32_t            dims[3];
    isocast_scalar_type type;
    isocast_vec3f       spacing;
    isocast_vec3f       origin;
    const void         *data;
    size_t              data_size;
    isocast_release_fn  release_fn;
    void               *release_user_data;
} first_version_volume_desc;

#if ABI_LP64
ABI_STATIC(sizeof(first_version_volume_desc) == 80);
#endif
ABI_STATIC(sizeof(first_version_volume_desc) == offsetof(isocast_volume_desc, reserved));
ABI_STATIC(offsetof(first_version_volume_desc, release_user_data) ==
           offsetof(isocast_volume_desc, release_user_data));

static void older_volume_desc(void **state)
{
    static const float samples[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    union { first_version_volume_desc old; isocast_volume_desc cur; unsigned char bytes[256]; } u;
    isocast_volume *v = (isocast_volume *)(uintptr_t)0x1;
    double got = -1.0;
    (void)state;
    /* Whatever lies past the old struct must not matter: fill it with garbage. */
    memset(u.bytes, 0x5A, sizeof u.bytes);
    memset(&u.old, 0, sizeof u.old);
    u.old.size = sizeof u.old;
    u.old.dims[0] = u.old.dims[1] = u.old.dims[2] = 2;
    u.old.type = ISOCAST_SCALAR_F32;
    u.old.data = samples;
    u.old.data_size = sizeof samples;
    /* An old caller's desc, which ends before the reserved words, still works. */
    assert_int_equal(isocast_volume_create(&v, &u.cur), ISOCAST_OK);
    assert_int_equal(isocast_volume_get_value(v, 1, 1, 1, &got), ISOCAST_OK);
    assert_true(got == 7.0);
    isocast_volume_release(v);
    v = (isocast_volume *)(uintptr_t)0x1;
    /* One byte short of the first layout is not a layout we ever published. */
    u.old.size = sizeof u.old - 1;
    assert_int_equal(isocast_volume_create(&v, &u.cur), ISOCAST_ERR_ABI_MISMATCH);
    assert_null(v);
    assert_true(isocast_last_error_message()[0] != '\0');
    u.old.size = sizeof u.old;

    /* The same fields in today's full desc (112 bytes on LP64) are accepted. */
    memset(u.bytes, 0, sizeof u.bytes);
    u.old.size = sizeof(isocast_volume_desc);
    u.old.dims[0] = u.old.dims[1] = u.old.dims[2] = 2;
    u.old.type = ISOCAST_SCALAR_F32;
    u.old.data = samples;
    u.old.data_size = sizeof samples;
    assert_ok(isocast_volume_create(&v, &u.cur));
    assert_ok(isocast_volume_get_value(v, 1, 1, 1, &got));
    assert_true(got == 7.0);
    isocast_volume_release(v);

    /* ... but a reserved word that is not zero is refused. */
    u.cur.reserved[2] = 1;
    v = (isocast_volume *)(uintptr_t)0x1;
    assert_int_equal(isocast_volume_create(&v, &u.cur), ISOCAST_ERR_INVALID_ARGUMENT);
    assert_null(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(struct_layouts_lp64),
        cmocka_unit_test(init_macros),
        cmocka_unit_test(frame_info_size),
        cmocka_unit_test(older_volume_desc),
    };
    return cmocka_run_group_tests_name("abi_layout", tests, NULL, NULL);
}
