/* test_index_wb.c - the index against brute force (white box: reads the private structures). */
#include "testutil.h"
#include "isocast_internal.h"

#include <stdlib.h>
#include <string.h>

typedef struct { double lo, hi; } brange;

/* Brute-force range over the finite cells [c0, c1) of volume v. */
static brange brute(const isocast_index *x, const uint32_t c0[3], const uint32_t c1[3])
{
    brange r = { INFINITY, -INFINITY };
    uint32_t i, j, k;
    int q;
    for (k = c0[2]; k < c1[2]; k++)
        for (j = c0[1]; j < c1[1]; j++)
            for (i = c0[0]; i < c1[0]; i++) {
                double c[8], lo = INFINITY, hi = -INFINITY;
                int ok = 1;
                isocast__load_cell(x->samples, i, j, k, c);
                for (q = 0; q < 8; q++) {
                    if (!isfinite(c[q])) ok = 0;
                    if (c[q] < lo) lo = c[q];
                    if (c[q] > hi) hi = c[q];
                }
                if (!ok) continue;
                if (lo < r.lo) r.lo = lo;
                if (hi > r.hi) r.hi = hi;
            }
    return r;
}

static void box_cells(const isocast_index *x, const uint32_t org[3], uint32_t size, uint32_t c0[3], uint32_t c1[3])
{
    int a;
    for (a = 0; a < 3; a++) {
        c0[a] = org[a] < x->cells[a] ? org[a] : x->cells[a];
        c1[a] = org[a] + size < x->cells[a] ? org[a] + size : x->cells[a];
    }
}

static int exact_codes(const isocast_index *x)
{
    return x->code_scale == 1.0 && !isocast__type_is_float(x->samples->type);
}

static void check_code_range(const isocast_index *x, isocast__range q, brange b)
{
    if (!(b.lo <= b.hi)) {                    /* no finite cell: must be empty */
        assert_true(q.lo > q.hi);
        return;
    }
    assert_true(q.lo <= q.hi);
    assert_true(isocast__code_value(x, q.lo) <= b.lo);
    assert_true(isocast__code_value(x, q.hi) >= b.hi);
    if (exact_codes(x)) {
        assert_true(isocast__code_value(x, q.lo) == b.lo);
        assert_true(isocast__code_value(x, q.hi) == b.hi);
    }
}

static void check_nibble(const isocast_index *x, isocast__range blk, uint8_t nib, brange b)
{
    int lo = nib & 15, hi = nib >> 4;
    double span = (double)blk.hi - (double)blk.lo;
    if (!(b.lo <= b.hi)) { assert_true(lo > hi); return; }
    assert_true(lo <= hi);
    assert_true(isocast__code_value(x, 0) + ((double)blk.lo + lo * span / 15.0) * x->code_scale <= b.lo + 1e-9 * fabs(b.lo));
    assert_true(isocast__code_value(x, 0) + ((double)blk.lo + hi * span / 15.0) * x->code_scale >= b.hi - 1e-9 * fabs(b.hi));
}

static void check_blocks(const isocast_index *x)
{
    uint32_t bx, by, bz;
    for (bz = 0; bz < x->nb[2]; bz++)
        for (by = 0; by < x->nb[1]; by++)
            for (bx = 0; bx < x->nb[0]; bx++) {
                uint64_t id = isocast__block_id(x, bx, by, bz);
                uint32_t org[3] = {bx * x->block, by * x->block, bz * x->block}, c0[3], c1[3];
                const uint8_t *nib = x->block_nibbles + id * x->nodes_per_block;
                int c, l, a;
                box_cells(x, org, x->block, c0, c1);
                check_code_range(x, x->block_range[id], brute(x, c0, c1));
                for (c = 0; c < 8; c++) {
                    uint32_t half = x->block / 2, corg[3];
                    for (a = 0; a < 3; a++) corg[a] = org[a] + half * (uint32_t)((c >> a) & 1);
                    box_cells(x, corg, half, c0, c1);
                    check_nibble(x, x->block_range[id], nib[c], brute(x, c0, c1));
                    if (x->block == 8)
                        for (l = 0; l < 8; l++) {
                            uint32_t lorg[3];
                            for (a = 0; a < 3; a++) lorg[a] = corg[a] + 2u * (uint32_t)((l >> a) & 1);
                            box_cells(x, lorg, 2, c0, c1);
                            check_nibble(x, x->block_range[id], nib[8 + 8 * c + l], brute(x, c0, c1));
                        }
                }
            }
}

/* Every block is a leaf of exactly one node; every node's range is exact over its box. */
static void check_bono(const isocast_index *x)
{
    uint8_t *seen = (uint8_t *)calloc(x->num_blocks ? x->num_blocks : 1, 1);
    uint32_t i;
    uint64_t b;
    for (i = 0; i < x->num_nodes; i++) {
        const isocast__bono_node *n = &x->nodes[i];
        uint32_t org[3], c0[3], c1[3];
        int a, oct;
        for (a = 0; a < 3; a++) {
            uint64_t lo = (uint64_t)n->org[a] * x->block, hi = lo + ((uint64_t)x->block << n->l2[a]);
            c0[a] = (uint32_t)(lo < x->cells[a] ? lo : x->cells[a]);
            c1[a] = (uint32_t)(hi < x->cells[a] ? hi : x->cells[a]);
            org[a] = n->org[a];
        }
        check_code_range(x, n->range, brute(x, c0, c1));
        if (n->first != ISOCAST__BLOCK_CHILDREN) continue;
        for (oct = 0; oct < 8; oct++)
            if (n->mask & (1u << oct)) {
                uint64_t id = isocast__block_id(x, org[0] + (uint32_t)(oct & 1), org[1] + (uint32_t)((oct >> 1) & 1),
                                                org[2] + (uint32_t)((oct >> 2) & 1));
                assert_true(id < x->num_blocks);
                seen[id]++;
            }
    }
    for (b = 0; b < x->num_blocks; b++) assert_int_equal(seen[b], 1);
    free(seen);
}

static isocast_volume *random_volume(const uint32_t dims[3], isocast_scalar_type type, uint64_t seed,
                                     double nan_fraction)
{
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *v = NULL;
    size_t n = (size_t)dims[0] * dims[1] * dims[2], i;
    size_t elem = isocast_scalar_size(type);
    unsigned char *data = (unsigned char *)malloc(n * elem);
    for (i = 0; i < n; i++) {
        double u = tu_uniform(&seed);
        switch (type) {
        case ISOCAST_SCALAR_U8: data[i] = (uint8_t)(u * 255.0); break;
        case ISOCAST_SCALAR_U16: ((uint16_t *)data)[i] = (uint16_t)(u * 65535.0); break;
        case ISOCAST_SCALAR_I16: ((int16_t *)data)[i] = (int16_t)(u * 65535.0 - 32768.0); break;
        case ISOCAST_SCALAR_F32:
            ((float *)data)[i] = tu_uniform(&seed) < nan_fraction ? (i & 1 ? NAN : INFINITY) : (float)(u * 100.0 - 50.0);
            break;
        default:
            ((double *)data)[i] = tu_uniform(&seed) < nan_fraction ? NAN : u * 1e6;
        }
    }
    d.dims[0] = dims[0]; d.dims[1] = dims[1]; d.dims[2] = dims[2];
    d.type = type;
    d.data = data;
    d.data_size = n * elem;
    assert_ok(isocast_volume_create(&v, &d));
    free(data);
    return v;
}

static void index_matches_brute_force(void **state)
{
    static const uint32_t shapes[][3] = {
        {37, 61, 19}, {37, 1, 19}, {1, 1, 1}, {2, 2, 2}, {9, 9, 9}, {17, 5, 33}, {3, 2, 40}};
    static const isocast_scalar_type types[] = {ISOCAST_SCALAR_U8, ISOCAST_SCALAR_U16, ISOCAST_SCALAR_I16,
                                                ISOCAST_SCALAR_F32, ISOCAST_SCALAR_F64};
    size_t s, t;
    uint32_t b;
    (void)state;
    for (s = 0; s < sizeof shapes / sizeof shapes[0]; s++)
        for (t = 0; t < sizeof types / sizeof types[0]; t++)
            for (b = 4; b <= 8; b += 4) {
                isocast_index_desc d = ISOCAST_INDEX_DESC_INIT;
                isocast_volume *v = random_volume(shapes[s], types[t], 17 + s * 7 + t, 0.01);
                isocast_index *x = NULL;
                d.block_size = b;
                d.num_threads = (uint32_t)(1 + s % 3);
                assert_ok(isocast_index_build(&x, v, &d));
                check_blocks(x);
                check_bono(x);
                isocast_index_release(x);
                isocast_volume_release(v);
            }
}

/* The cull is inclusive: iso == max (and == min) of a block is a candidate. */
static void cull_is_inclusive(void **state)
{
    uint32_t dims[3] = {9, 9, 9};
    isocast_volume *v = random_volume(dims, ISOCAST_SCALAR_U8, 99, 0.0);
    isocast_index *x = NULL;
    uint64_t id;
    (void)state;
    assert_ok(isocast_index_build(&x, v, NULL));
    for (id = 0; id < x->num_blocks; id++) {
        isocast__range r = x->block_range[id];
        double lo = isocast__code_value(x, r.lo), hi = isocast__code_value(x, r.hi);
        assert_true(isocast__range_hits(r, isocast__iso_to_codes(x, hi)));
        assert_true(isocast__range_hits(r, isocast__iso_to_codes(x, lo)));
        assert_false(isocast__range_hits(r, isocast__iso_to_codes(x, hi + 0.5)));
        assert_false(isocast__range_hits(r, isocast__iso_to_codes(x, lo - 0.5)));
    }
    isocast_index_release(x);
    isocast_volume_release(v);
}

/* NaN/Inf samples make every touching cell empty: a volume that is all NaN has empty ranges. */
static void nonfinite_cells_are_empty(void **state)
{
    float data[27];
    isocast_volume_desc d = ISOCAST_VOLUME_DESC_INIT;
    isocast_volume *v = NULL;
    isocast_index *x = NULL;
    int i;
    (void)state;
    for (i = 0; i < 27; i++) data[i] = 1.0f;
    data[13] = NAN;               /* the centre sample touches all 8 cells */
    d.dims[0] = d.dims[1] = d.dims[2] = 3;
    d.type = ISOCAST_SCALAR_F32;
    d.data = data;
    d.data_size = sizeof data;
    assert_ok(isocast_volume_create(&v, &d));
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_int_equal(x->num_blocks, 1);
    assert_true(x->block_range[0].lo > x->block_range[0].hi);
    assert_true(x->nodes[0].range.lo > x->nodes[0].range.hi);
    isocast_index_release(x);
    isocast_volume_release(v);
}

/* The paper's compact index: <= 15% of the data for 4^3 blocks on uint16. */
static void index_overhead_target(void **state)
{
    uint32_t dims[3] = {128, 128, 128};
    isocast_volume *v = random_volume(dims, ISOCAST_SCALAR_U16, 5, 0.0);
    isocast_index *x = NULL;
    isocast_index_info info = ISOCAST_INDEX_INFO_INIT;
    double data = 128.0 * 128.0 * 128.0 * 2.0;
    (void)state;
    assert_ok(isocast_index_build(&x, v, NULL));
    assert_ok(isocast_index_get_info(x, &info));
    assert_int_equal(info.block_size, 4);
    assert_int_equal(info.num_blocks, 32ull * 32 * 32);
    assert_true((double)info.index_bytes / data <= 0.15);
    assert_true(info.sample_bytes >= (uint64_t)data);
    isocast_index_release(x);
    isocast_volume_release(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(index_matches_brute_force),
        cmocka_unit_test(cull_is_inclusive),
        cmocka_unit_test(nonfinite_cells_are_empty),
        cmocka_unit_test(index_overhead_target),
    };
    return cmocka_run_group_tests_name("index", tests, NULL, NULL);
}
